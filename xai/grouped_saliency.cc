#include "xai/grouped_saliency.h"

#include <stdexcept>

namespace utm::xai {

std::vector<GroupSaliency> groupSaliency(const std::vector<FeatureInfo>& features,
                                         std::span<const double> mean_abs) {
  if (features.size() != mean_abs.size()) {
    throw std::invalid_argument("groupSaliency: " + std::to_string(features.size()) +
                                " features but " + std::to_string(mean_abs.size()) + " values");
  }
  std::vector<GroupSaliency> out;
  for (const auto& g : featureGroups(features)) out.push_back({g, 0, 0.0, 0.0, 0.0});
  double total = 0.0;
  for (std::size_t j = 0; j < features.size(); ++j) {
    for (auto& g : out) {
      if (g.group == features[j].group) {
        g.num_features += 1;
        g.sum += mean_abs[j];
        break;
      }
    }
    total += mean_abs[j];
  }
  for (auto& g : out) {
    g.mean = g.sum / g.num_features;
    g.share = total > 0.0 ? g.sum / total : 0.0;
  }
  return out;
}

}  // namespace utm::xai
