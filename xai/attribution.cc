#include "xai/attribution.h"

#include <cmath>
#include <stdexcept>

namespace utm::xai {

std::string targetName(AttributionTarget target) {
  return target == AttributionTarget::kLogProb ? "log_prob" : "logit";
}

AttributionTarget parseTarget(const std::string& name) {
  if (name == "logit") return AttributionTarget::kChosenLogit;
  if (name == "log_prob") return AttributionTarget::kLogProb;
  throw std::invalid_argument("unknown attribution target '" + name +
                              "' (expected logit or log_prob)");
}

std::vector<double> AttributionMatrix::columnMeans() const {
  std::vector<double> m(cols, 0.0);
  for (int i = 0; i < rows; ++i) {
    const auto r = row(i);
    for (int j = 0; j < cols; ++j) m[j] += r[j];
  }
  if (rows > 0) {
    for (double& v : m) v /= rows;
  }
  return m;
}

std::vector<double> AttributionMatrix::columnMeans(std::span<const int> row_indices) const {
  std::vector<double> m(cols, 0.0);
  for (int i : row_indices) {
    const auto r = row(i);
    for (int j = 0; j < cols; ++j) m[j] += r[j];
  }
  if (!row_indices.empty()) {
    for (double& v : m) v /= static_cast<double>(row_indices.size());
  }
  return m;
}

std::vector<double> AttributionMatrix::columnStds() const {
  std::vector<double> m = columnMeans();
  std::vector<double> s(cols, 0.0);
  if (rows < 2) return s;
  for (int i = 0; i < rows; ++i) {
    const auto r = row(i);
    for (int j = 0; j < cols; ++j) s[j] += (r[j] - m[j]) * (r[j] - m[j]);
  }
  for (double& v : s) v = std::sqrt(v / (rows - 1));
  return s;
}

}  // namespace utm::xai
