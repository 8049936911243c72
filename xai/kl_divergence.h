// Method (4): policy divergence (Kullback-Leibler) of a policy from a baseline policy.
//
// Definition: over the same recorded states s_i, D_i = KL(pi_P(.|s_i) || pi_B(.|s_i)) =
// sum_a pi_P(a|s_i) (ln pi_P(a|s_i) - ln pi_B(a|s_i)), computed from log-softmax of the logits
// (no clipping needed, always finite). P is the explained policy (Phase 3), B the baseline
// (Phase 1). Reported: mean, std, median, max over states, the fraction of states whose greedy
// actions differ, and the mean per adversary-distance bin.
#pragma once

#include <span>
#include <vector>

#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

/// KL(p || q) of two distributions (same size, each sums to 1), nats. Terms with p_a = 0 are
/// 0; a term with p_a > 0 and q_a = 0 makes the result +inf.
double klDivergence(std::span<const double> p, std::span<const double> q);

/// KL(softmax(zp) || softmax(zq)) from logits (same size), nats; finite and >= 0.
double klFromLogits(std::span<const float> zp, std::span<const float> zq);

struct PolicyDivergence {
  int states = 0;
  double mean = 0.0;                 ///< nats
  double std = 0.0;                  ///< sample std, nats
  double median = 0.0;               ///< nats
  double max = 0.0;                  ///< nats
  double greedy_disagreement = 0.0;  ///< fraction of states where argmax actions differ
  std::vector<double> per_state;     ///< D_i for each decision, in input order
  std::vector<double> bin_edges;     ///< distance edges used for by_distance (m)
  std::vector<double> by_distance;   ///< mean D per distance bin (NaN for empty bins)
  std::vector<int> by_distance_count;
};

/// Divergence of `policy` from `baseline` over the observations of `decisions`. Both models
/// must have the same obsDim() and numActions() (std::invalid_argument otherwise).
PolicyDivergence policyDivergence(const PolicyModel& policy, const PolicyModel& baseline,
                                  std::span<const Decision> decisions,
                                  std::span<const double> distance_edges);

}  // namespace utm::xai
