#include "xai/data_attribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace utm::xai {
namespace {

/// Relative std below which a feature counts as constant (float rounding of a constant input).
constexpr double kConstantTolerance = 1e-9;

}  // namespace

AttributionMatrix dataDeviationAttribution(std::span<const Decision> decisions, int obs_dim) {
  if (obs_dim < 1) throw std::invalid_argument("dataDeviationAttribution: obs_dim < 1");
  const int n = static_cast<int>(decisions.size());
  AttributionMatrix m(n, obs_dim);
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(decisions[i].obs.size()) != obs_dim) {
      throw std::invalid_argument("dataDeviationAttribution: decision " + std::to_string(i) +
                                  " has " + std::to_string(decisions[i].obs.size()) + " features");
    }
    for (int j = 0; j < obs_dim; ++j) m.row(i)[j] = decisions[i].obs[j];
  }
  const std::vector<double> mu = m.columnMeans();
  const std::vector<double> sigma = m.columnStds();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < obs_dim; ++j) {
      double& a = m.row(i)[j];
      const bool varies = sigma[j] > kConstantTolerance * std::max(1.0, std::abs(mu[j]));
      a = varies ? std::abs(a - mu[j]) / sigma[j] : 0.0;
    }
  }
  return m;
}

}  // namespace utm::xai
