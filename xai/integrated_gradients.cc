#include "xai/integrated_gradients.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "xai/saliency.h"
#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::xai {

const char* baselineName(IgBaseline b) {
  return b == IgBaseline::kZeros ? "zeros" : "mean_observation";
}

IgResult integratedGradients(const PolicyModel& model, std::span<const float> x,
                             std::span<const float> baseline, int action, AttributionTarget target,
                             int steps) {
  if (steps < 1)
    throw std::invalid_argument("integratedGradients: steps " + std::to_string(steps) + " < 1");
  const int d = model.obsDim();
  IgResult r;
  r.attribution.assign(d, 0.0);
  std::vector<float> p(d);
  std::vector<double> g(d);
  for (int k = 0; k < steps; ++k) {
    const double alpha = (k + 0.5) / steps;
    for (int j = 0; j < d; ++j) {
      p[j] = static_cast<float>(baseline[j] + alpha * (static_cast<double>(x[j]) - baseline[j]));
    }
    targetGradient(model, p, action, target, g);
    for (int j = 0; j < d; ++j) r.attribution[j] += g[j];
  }
  double sum = 0.0;
  for (int j = 0; j < d; ++j) {
    r.attribution[j] *= (static_cast<double>(x[j]) - baseline[j]) / steps;
    sum += r.attribution[j];
  }
  r.f_x = targetValue(model, x, action, target);
  r.f_baseline = targetValue(model, baseline, action, target);
  r.completeness_gap = std::abs(sum - (r.f_x - r.f_baseline));
  return r;
}

IgSummary integratedGradientsSummary(const PolicyModel& model, std::span<const Decision> decisions,
                                     std::span<const double> mean_abs_saliency,
                                     const IgOptions& options) {
  if (options.steps.empty()) throw std::invalid_argument("IG: no step counts");
  for (int s : options.steps) {
    if (s < 1) throw std::invalid_argument("IG: step count " + std::to_string(s) + " < 1");
  }
  if (options.max_decisions < 1) throw std::invalid_argument("IG: max_decisions < 1");
  const int d = model.obsDim();
  IgSummary r;
  r.baseline_kind = options.baseline;
  r.baseline = options.baseline == IgBaseline::kZeros ? std::vector<float>(d, 0.0f)
                                                      : meanObservation(decisions, d);
  const auto sample =
      sampleIndices(static_cast<int>(decisions.size()), options.max_decisions, options.seed);
  r.decisions = static_cast<int>(sample.size());
  std::vector<int> steps = options.steps;
  std::sort(steps.begin(), steps.end());
  r.mean_abs_attribution.assign(d, 0.0);
  for (int s : steps) {
    IgStepError e;
    e.steps = s;
    double gap_sum = 0.0, df_sum = 0.0, rel_sum = 0.0;
    int rel_n = 0;
    const bool last = (s == steps.back());
    for (int i : sample) {
      const auto& dec = decisions[i];
      const IgResult ig =
          integratedGradients(model, dec.obs, r.baseline, dec.action, options.target, s);
      const double df = std::abs(ig.f_x - ig.f_baseline);
      gap_sum += ig.completeness_gap;
      df_sum += df;
      if (df >= 1e-6) {
        const double rel = ig.completeness_gap / df;
        rel_sum += rel;
        ++rel_n;
        e.max_error = std::max(e.max_error, rel);
      }
      if (last) {
        for (int j = 0; j < d; ++j) r.mean_abs_attribution[j] += std::abs(ig.attribution[j]);
      }
    }
    e.pooled_error = df_sum > 0.0 ? gap_sum / df_sum : 0.0;
    e.mean_error = rel_n > 0 ? rel_sum / rel_n : 0.0;
    r.errors.push_back(e);
  }
  if (!sample.empty()) {
    for (double& v : r.mean_abs_attribution) v /= static_cast<double>(sample.size());
  }
  r.spearman_vs_saliency = (static_cast<int>(mean_abs_saliency.size()) == d && d >= 2)
                               ? spearman(r.mean_abs_attribution, mean_abs_saliency)
                               : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace utm::xai
