// Method (1): gradient saliency per feature.
//
// Definition: for decision i with observation s_i and taken action a_i, the saliency of feature
// j is S_ij = |d f(s_i) / d s_ij|, where f is the attribution target (default: the logit of the
// taken action, z_{a_i}; optionally log pi(a_i|s_i)). The per-feature saliency of a data set is
// the mean over decisions, mean_i S_ij ("mean |gradient|"). Gradients are taken with respect to
// the observation exactly as the policy receives it.
//
// Optional scaling (AttributionScale), which makes saliency comparable across features with
// different units (m, m/s, flags):
//  - kInputScale (the pipeline default): S_ij is multiplied by s_j, the model's own input scale
//    (PolicyModel::inputScale(), the training std of the normaliser), so S_ij = |d f / d z_ij|,
//    the gradient in the standardised space the network computes in. It depends only on the
//    model, which is what the parameter-randomisation sanity check requires of an explanation.
//  - kFeatureStd: S_ij is multiplied by sigma_j, the sample std of feature j over the
//    evaluation decisions ("change of the target per one-standard-deviation change of the
//    feature in this data"). The factor sigma_j / s_j is shared by every network behind the same
//    normaliser, trained or random, so this variant fails the randomisation check by
//    construction more easily; it is kept for comparison. Features that never vary get 0.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

/// Scaling applied to |gradient| saliency.
enum class AttributionScale {
  kRaw,         ///< |d f / d x_j| in target units per feature unit
  kFeatureStd,  ///< |d f / d x_j| * sigma_j (sample std of feature j over the decisions)
  kInputScale,  ///< |d f / d x_j| * s_j (the model's input scale; raw if it has none)
};

/// "raw", "feature_std" or "input_scale".
std::string scaleName(AttributionScale scale);

/// Sample standard deviation of every feature over `decisions` (obs_dim values; 0 if < 2).
std::vector<double> featureStd(std::span<const Decision> decisions, int obs_dim);

/// Multiplies column j of `m` by scale[j] (scale.size() == m.cols).
void scaleColumns(AttributionMatrix& m, std::span<const double> scale);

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
