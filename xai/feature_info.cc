#include "xai/feature_info.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace utm::xai {

std::vector<FeatureInfo> genericFeatures(int n) {
  std::vector<FeatureInfo> out;
  out.reserve(std::max(n, 0));
  for (int i = 0; i < n; ++i) {
    std::string name = "f";
    name += std::to_string(i);
    out.push_back({name, "all"});
  }
  return out;
}

std::vector<std::string> featureGroups(const std::vector<FeatureInfo>& features) {
  std::vector<std::string> groups;
  for (const auto& f : features) {
    if (std::find(groups.begin(), groups.end(), f.group) == groups.end()) {
      groups.push_back(f.group);
    }
  }
  return groups;
}

void validateFeatures(const std::vector<FeatureInfo>& features, int obs_dim) {
  if (static_cast<int>(features.size()) != obs_dim) {
    throw std::invalid_argument("feature list has " + std::to_string(features.size()) +
                                " entries, observation has " + std::to_string(obs_dim));
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < features.size(); ++i) {
    const auto& f = features[i];
    if (f.name.empty()) {
      throw std::invalid_argument("feature " + std::to_string(i) + " has an empty name");
    }
    if (f.group.empty()) {
      throw std::invalid_argument("feature '" + f.name + "' has an empty group");
    }
    if (!seen.insert(f.name).second) {
      throw std::invalid_argument("duplicate feature name '" + f.name + "'");
    }
  }
}

}  // namespace utm::xai
