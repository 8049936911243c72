// Attribution target and the per-decision attribution matrix shared by saliency, integrated
// gradients, consistency, deletion curves and the randomisation check.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace utm::xai {

/// Scalar output of the policy that attributions explain.
enum class AttributionTarget {
  kChosenLogit,  ///< logit of the action taken (default): f(s) = z_a(s)
  kLogProb,      ///< log pi(a|s) of the action taken
};

/// "logit" or "log_prob".
std::string targetName(AttributionTarget target);

/// Parses "logit" / "log_prob"; throws std::invalid_argument otherwise.
AttributionTarget parseTarget(const std::string& name);

/// Row-major rows x cols matrix of attributions: one row per decision, one column per feature.
struct AttributionMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> data;  ///< rows * cols values

  AttributionMatrix() = default;
  AttributionMatrix(int r, int c) : rows(r), cols(c), data(static_cast<std::size_t>(r) * c) {}

  std::span<double> row(int i) {
    return {data.data() + static_cast<std::size_t>(i) * cols, static_cast<std::size_t>(cols)};
  }
  std::span<const double> row(int i) const {
    return {data.data() + static_cast<std::size_t>(i) * cols, static_cast<std::size_t>(cols)};
  }

  /// Column means over all rows (cols entries; zeros if rows == 0).
  std::vector<double> columnMeans() const;
  /// Column means over the given row indices (each in [0, rows)); zeros if empty.
  std::vector<double> columnMeans(std::span<const int> row_indices) const;
  /// Sample standard deviation of each column over all rows (0 when rows < 2).
  std::vector<double> columnStds() const;
};

}  // namespace utm::xai
