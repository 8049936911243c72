// Sanity check: permutation importance and its rank agreement with saliency.
//
// Definition: over a sample of decisions, feature j's column is shuffled across the sample
// (seeded Fisher-Yates permutation, `repeats` times). Importance of j:
//   kl_j   = mean_i KL(pi(.|s_i) || pi(.|s_i with s_ij permuted))   (primary, nats)
//   flip_j = fraction of i whose greedy action changes
// averaged over repeats (std over repeats reported). Agreement with saliency: Kendall tau-b
// (and Spearman) between the kl_j vector and the per-feature mean |saliency|.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

struct PermutationOptions {
  int repeats = 5;           ///< shuffles per feature (>= 1)
  int max_decisions = 2000;  ///< decisions sampled (>= 2)
  std::uint64_t seed = 17;
};

struct PermutationImportance {
  int decisions = 0;
  std::vector<double> kl_mean;    ///< per feature, nats
  std::vector<double> kl_std;     ///< per feature, sample std over repeats
  std::vector<double> flip_mean;  ///< per feature, fraction in [0, 1]
  std::vector<double> flip_std;
  double kendall_vs_saliency = 0.0;   ///< tau-b(kl_mean, mean |saliency|); NaN if not given
  double spearman_vs_saliency = 0.0;  ///< Spearman(kl_mean, mean |saliency|); NaN if not given
};

/// Permutation importance of every feature. `mean_abs_saliency` (obsDim() values or empty)
/// is only used for the agreement statistics. Throws std::invalid_argument on bad options.
PermutationImportance permutationImportance(const PolicyModel& model,
                                            std::span<const Decision> decisions,
                                            std::span<const double> mean_abs_saliency,
                                            const PermutationOptions& options = {});

}  // namespace utm::xai
