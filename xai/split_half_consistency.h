// Attribution consistency over random halves of the data units (e.g. generated encounters).
//
// Definition: the distinct group ids of the rows (one group = one data unit, e.g. one generated
// encounter with every decision flown on it, whatever the opponent) are shuffled `splits` times
// (split s uses its own seed derived from `seed`); the first floor(G/2) shuffled groups form
// half A, the remaining ceil(G/2) half B. The two halves never share a group, so decisions of one
// encounter never sit on both sides. For each split the per-feature mean attribution of A and of
// B is computed from their rows and the Spearman rank correlation (average ranks for ties) of the
// two vectors is taken. Reported: each split's Spearman, their mean and sample std (n - 1).
// Unlike consistency.h (five contiguous episode blocks, the paper's Table III), the halves are
// random, so the spread reflects sampling of the data units rather than their order.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "xai/attribution.h"

namespace utm::xai {

struct SplitHalfConsistency {
  int groups = 0;                ///< distinct group ids
  std::vector<double> spearman;  ///< one per split, in split order (NaN for a constant half)
  double mean = 0.0;             ///< mean over splits (NaN if any split is NaN)
  double std = 0.0;              ///< sample std over splits (0 for one split)
};

/// `group_of_row[i]` is the group of attribution row i (any int). Throws std::invalid_argument
/// when the sizes differ, splits < 1, there are fewer than 2 distinct groups or fewer than 2
/// columns.
SplitHalfConsistency splitHalfConsistency(const AttributionMatrix& attribution,
                                          std::span<const int> group_of_row, int splits = 100,
                                          std::uint64_t seed = 23);

}  // namespace utm::xai
