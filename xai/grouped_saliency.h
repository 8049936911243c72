// Method (2): saliency grouped by feature group.
//
// Definition: for group G, sum_G = sum_{j in G} mean_abs_j (primary: the group's total share of
// sensitivity) and mean_G = sum_G / |G| (per-feature average, fair across group sizes). share_G
// = sum_G / sum_j mean_abs_j. Groups appear in order of first appearance in the schema.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "xai/feature_info.h"

namespace utm::xai {

struct GroupSaliency {
  std::string group;
  int num_features = 0;
  double sum = 0.0;    ///< sum of per-feature mean |saliency| over the group (primary)
  double mean = 0.0;   ///< sum / num_features
  double share = 0.0;  ///< sum / total over all features, in [0, 1] (0 if the total is 0)
};

/// Groups `mean_abs` (one value per feature, same order as `features`). Throws
/// std::invalid_argument on a size mismatch.
std::vector<GroupSaliency> groupSaliency(const std::vector<FeatureInfo>& features,
                                         std::span<const double> mean_abs);

}  // namespace utm::xai
