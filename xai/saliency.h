// Method (1): gradient saliency per feature.
//
// Definition: for decision i with observation s_i and taken action a_i, the saliency of feature
// j is S_ij = |d f(s_i) / d s_ij|, where f is the attribution target (default: the logit of the
// taken action, z_{a_i}; optionally log pi(a_i|s_i)). The per-feature saliency of a data set is
// the mean over decisions, mean_i S_ij ("mean |gradient|"). Gradients are taken with respect to
// the observation exactly as the policy receives it (no extra normalisation).
#pragma once

#include <span>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

/// |d f / d obs| of one observation into `out` (obsDim() values, >= 0).
void saliency(const PolicyModel& model, std::span<const float> obs, int action,
              AttributionTarget target, std::span<double> out);

/// Signed gradient d f / d obs of one observation into `out` (obsDim() values).
void targetGradient(const PolicyModel& model, std::span<const float> obs, int action,
                    AttributionTarget target, std::span<double> out);

/// Value of the target f at `obs` for `action` (the logit, or log pi).
double targetValue(const PolicyModel& model, std::span<const float> obs, int action,
                   AttributionTarget target);

/// Per-decision saliency matrix (decisions.size() x obsDim()), row i for decisions[i] and its
/// taken action.
AttributionMatrix saliencyMatrix(const PolicyModel& model, std::span<const Decision> decisions,
                                 AttributionTarget target);

/// Per-feature summary of a saliency matrix.
struct SaliencySummary {
  std::vector<double> mean_abs;  ///< mean over decisions of |gradient| per feature
  std::vector<double> std_abs;   ///< sample std over decisions per feature
  std::vector<int> order;        ///< feature indices by decreasing mean_abs
  std::vector<int> rank;         ///< rank[j] = 1-based position of feature j in `order`
};

/// Summarises `m` (rows = decisions).
SaliencySummary summariseSaliency(const AttributionMatrix& m);

}  // namespace utm::xai
