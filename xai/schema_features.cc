#include "xai/schema_features.h"

namespace utm::xai {

std::vector<FeatureInfo> fromSchema(const std::vector<utm::Feature>& schema) {
  std::vector<FeatureInfo> out;
  out.reserve(schema.size());
  for (const auto& f : schema) out.push_back({f.name, f.group});
  return out;
}

}  // namespace utm::xai
