// Sanity check: integrated gradients (IG) with a completeness check.
//
// Definition: for target f (as for saliency), input x and baseline x' (default: the feature-wise
// mean observation of the evaluation decisions; zeros optional),
//   IG_j(x) = (x_j - x'_j) * (1/m) sum_{k=0}^{m-1} d f / d x_j at x' + ((k + 1/2)/m)(x - x')
// (midpoint Riemann sum with m steps). Completeness: sum_j IG_j = f(x) - f(x') in the limit.
// Completeness error of one decision: |sum_j IG_j - (f(x) - f(x'))| / |f(x) - f(x')|; over a
// data set the pooled error sum_i |sum_j IG_ij - df_i| / sum_i |df_i| is reported (robust to
// decisions with df ~ 0), plus the mean and max of per-decision errors over decisions with
// |df| >= 1e-6.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "xai/attribution.h"
#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

/// IG baseline choice.
enum class IgBaseline {
  kMeanObservation,  ///< feature-wise mean of the evaluation observations (default)
  kZeros,            ///< all-zero observation
};

/// "mean_observation" or "zeros".
const char* baselineName(IgBaseline b);

struct IgResult {
  std::vector<double> attribution;  ///< signed IG_j, obsDim() values
  double f_x = 0.0;                 ///< f(x)
  double f_baseline = 0.0;          ///< f(x')
  double completeness_gap = 0.0;    ///< |sum_j IG_j - (f(x) - f(x'))|
};

/// IG of one observation for `action`, `steps` >= 1 (std::invalid_argument otherwise).
IgResult integratedGradients(const PolicyModel& model, std::span<const float> x,
                             std::span<const float> baseline, int action, AttributionTarget target,
                             int steps);

struct IgStepError {
  int steps = 0;
  double pooled_error = 0.0;  ///< sum_i gap_i / sum_i |df_i|
  double mean_error = 0.0;    ///< mean of gap_i / |df_i| over decisions with |df_i| >= 1e-6
  double max_error = 0.0;
};

struct IgSummary {
  IgBaseline baseline_kind = IgBaseline::kMeanObservation;
  std::vector<float> baseline;               ///< x'
  int decisions = 0;                         ///< decisions evaluated (sampled)
  std::vector<IgStepError> errors;           ///< one per requested step count, ascending
  std::vector<double> mean_abs_attribution;  ///< mean_i |IG_ij| at the largest step count
  double spearman_vs_saliency = 0.0;         ///< rank agreement of mean |IG| with mean |saliency|
};

struct IgOptions {
  std::vector<int> steps = {16, 32, 64, 128};
  IgBaseline baseline = IgBaseline::kMeanObservation;
  AttributionTarget target = AttributionTarget::kChosenLogit;
  int max_decisions = 300;  ///< decisions sampled for IG (>= 1)
  std::uint64_t seed = 11;
};

/// IG over (a sample of) `decisions` for their taken actions. `mean_abs_saliency` (obsDim()
/// values, may be empty) is only used for spearman_vs_saliency (NaN when empty).
IgSummary integratedGradientsSummary(const PolicyModel& model, std::span<const Decision> decisions,
                                     std::span<const double> mean_abs_saliency,
                                     const IgOptions& options = {});

}  // namespace utm::xai
