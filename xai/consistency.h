// Method (10) and Table III: attribution consistency across episode splits.
//
// Definition: the distinct episode ids (ascending) are cut into `num_splits` (default 5)
// contiguous blocks of as-equal-as-possible size (block b holds episodes with position p in
// [b*E/S, (b+1)*E/S)). For each block the per-feature mean |saliency| is computed from its
// decisions; for each of the S(S-1)/2 pairs of blocks (10 for S = 5) the Spearman rank
// correlation (average ranks for ties) of the two per-feature vectors is taken. Reported: mean
// and sample standard deviation of the pair correlations.
#pragma once

#include <span>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"

namespace utm::xai {

struct SplitPair {
  int a = 0;
  int b = 0;
  double spearman = 0.0;
};

struct Consistency {
  int num_splits = 0;
  std::vector<int> split_episodes;               ///< episodes per split
  std::vector<int> split_decisions;              ///< decisions per split
  std::vector<std::vector<double>> split_means;  ///< [split][feature] mean |saliency|
  std::vector<SplitPair> pairs;                  ///< a < b, lexicographic order
  double mean = 0.0;                             ///< mean Spearman over pairs
  double std = 0.0;                              ///< sample std over pairs
};

/// `saliency` rows correspond to `decisions` (same count). Throws std::invalid_argument when
/// num_splits < 2, the sizes differ, or there are fewer distinct episodes than splits.
Consistency attributionConsistency(const AttributionMatrix& saliency,
                                   std::span<const Decision> decisions, int num_splits = 5);

}  // namespace utm::xai
