// Names and groups of observation features as the XAI library sees them.
//
// The simulator's feature schema (name, group, unit, bounds) maps onto this plain struct; the
// XAI code only needs the display name and the group used by grouped saliency.
#pragma once

#include <string>
#include <vector>

namespace utm::xai {

/// One observation feature.
struct FeatureInfo {
  std::string name;   ///< unique display name, e.g. "cl_left"
  std::string group;  ///< group label, e.g. "own", "adversary", "friend", "goal", "clearance"
};

/// Generic names "f0".."f{n-1}", all in group "all"; n >= 0.
std::vector<FeatureInfo> genericFeatures(int n);

/// Distinct group labels in order of first appearance.
std::vector<std::string> featureGroups(const std::vector<FeatureInfo>& features);

/// Throws std::invalid_argument if `features` does not have `obs_dim` entries, a name is empty
/// or duplicated, or a group label is empty.
void validateFeatures(const std::vector<FeatureInfo>& features, int obs_dim);

}  // namespace utm::xai
