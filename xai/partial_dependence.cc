#include "xai/partial_dependence.h"

#include <stdexcept>
#include <string>

#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::xai {

PartialDependence partialDependence(const PolicyModel& model, std::span<const Decision> decisions,
                                    int feature, const PartialDependenceOptions& options) {
  if (feature < 0 || feature >= model.obsDim()) {
    throw std::invalid_argument("partialDependence: feature " + std::to_string(feature) +
                                " out of range");
  }
  if (options.grid_points < 2) {
    throw std::invalid_argument("partialDependence: grid_points " +
                                std::to_string(options.grid_points) + " < 2");
  }
  if (!(options.lo_quantile >= 0.0 && options.lo_quantile < options.hi_quantile &&
        options.hi_quantile <= 1.0)) {
    throw std::invalid_argument("partialDependence: bad quantiles " +
                                std::to_string(options.lo_quantile) + ", " +
                                std::to_string(options.hi_quantile));
  }
  if (options.max_samples < 1) throw std::invalid_argument("partialDependence: max_samples < 1");
  if (decisions.empty()) throw std::invalid_argument("partialDependence: no decisions");

  std::vector<double> column;
  column.reserve(decisions.size());
  for (const auto& d : decisions) column.push_back(d.obs[feature]);
  const double lo = percentile(column, options.lo_quantile);
  const double hi = percentile(column, options.hi_quantile);

  PartialDependence r;
  r.feature = feature;
  const int g_n = options.grid_points;
  for (int g = 0; g < g_n; ++g) r.grid.push_back(lo + (hi - lo) * g / (g_n - 1));
  r.sample = sampleIndices(static_cast<int>(decisions.size()), options.max_samples, options.seed);
  const int k = model.numActions();
  r.pd.assign(g_n, std::vector<double>(k, 0.0));
  std::vector<float> x;
  for (int i : r.sample) {
    x = decisions[i].obs;
    std::vector<std::vector<double>> line(g_n);
    for (int g = 0; g < g_n; ++g) {
      x[feature] = static_cast<float>(r.grid[g]);
      line[g] = actionProbabilities(model, x);
      for (int a = 0; a < k; ++a) r.pd[g][a] += line[g][a];
    }
    r.ice.push_back(std::move(line));
  }
  for (auto& row : r.pd) {
    for (double& v : row) v /= static_cast<double>(r.sample.size());
  }
  return r;
}

}  // namespace utm::xai
