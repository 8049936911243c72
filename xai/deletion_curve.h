// Sanity check: deletion curve (saliency order versus random order).
//
// Definition: for each sampled decision i, the reference action is the greedy action
// a*_i = argmax pi(.|s_i). Features are "deleted" (set to the baseline value, default the
// feature-wise mean observation) cumulatively, k = 0..d, either in the decision's own order of
// decreasing |saliency| (ties by index) or in a random order (`random_orders` seeded
// permutations per decision, averaged). Two curves over the deleted fraction k/d:
//   retained probability  P(k) = mean_i pi(a*_i | s_i with k features deleted)   (primary)
//   decision agreement    A(k) = fraction of i whose greedy action is still a*_i
// The area under each curve (trapezoid over k/d in [0, 1]) is reported; a faithful saliency
// makes the saliency-order area clearly smaller than the random-order area.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

struct DeletionOptions {
  int random_orders = 10;    ///< random permutations per decision (>= 1)
  int max_decisions = 1000;  ///< decisions sampled (>= 1)
  std::uint64_t seed = 13;
};

struct DeletionCurve {
  int decisions = 0;
  std::vector<double> fraction;            ///< k / d, k = 0..d
  std::vector<double> saliency_prob;       ///< P(k), saliency order
  std::vector<double> random_prob;         ///< P(k), random order
  std::vector<double> saliency_agreement;  ///< A(k), saliency order
  std::vector<double> random_agreement;    ///< A(k), random order
  double auc_saliency = 0.0;               ///< area under saliency_prob (primary)
  double auc_random = 0.0;                 ///< area under random_prob (primary)
  double auc_saliency_agreement = 0.0;
  double auc_random_agreement = 0.0;
};

/// `saliency` rows correspond to `decisions`; `baseline` has obsDim() values. Throws
/// std::invalid_argument on size mismatches or bad options.
DeletionCurve deletionCurve(const PolicyModel& model, std::span<const Decision> decisions,
                            const AttributionMatrix& saliency, std::span<const float> baseline,
                            const DeletionOptions& options = {});

}  // namespace utm::xai
