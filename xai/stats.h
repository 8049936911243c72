// Descriptive and rank statistics used by the XAI metrics.
#pragma once

#include <span>
#include <vector>

namespace utm::xai {

/// Mean and standard deviation of a sample.
struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (divisor n - 1; 0 when n < 2)
  int n = 0;         ///< number of values
};

/// Arithmetic mean (0 for an empty span).
double mean(std::span<const double> values);

/// Mean and sample standard deviation (n - 1 divisor) of `values`.
MeanStd meanStd(std::span<const double> values);

/// Percentile q in [0, 1] of `values` (non-empty) with linear interpolation between order
/// statistics (position q * (n - 1), "type 7"). Throws std::invalid_argument on empty input or
/// q outside [0, 1].
double percentile(std::span<const double> values, double q);

/// 1-based ranks of `values` (ascending); tied values receive the average of the ranks they
/// span, e.g. {10, 20, 20, 30} -> {1, 2.5, 2.5, 4}.
std::vector<double> averageRanks(std::span<const double> values);

/// Pearson correlation of x and y (same size >= 2). NaN if either has zero variance.
/// Throws std::invalid_argument on a size mismatch or fewer than 2 values.
double pearson(std::span<const double> x, std::span<const double> y);

/// Spearman rank correlation: Pearson correlation of the average ranks (exact with ties).
/// Range [-1, 1]; NaN if either input is constant. Same preconditions as pearson().
double spearman(std::span<const double> x, std::span<const double> y);

/// Kendall tau-b: (C - D) / sqrt((n0 - n1) (n0 - n2)) with C/D the concordant/discordant
/// pairs, n0 = n(n-1)/2, n1/n2 the pairs tied in x/y (pairs tied in both count in both).
/// Range [-1, 1]; NaN if either input is constant. Same preconditions as pearson(). O(n^2).
double kendallTauB(std::span<const double> x, std::span<const double> y);

/// Indices that sort `values` in descending order; ties keep ascending index order.
std::vector<int> descendingOrder(std::span<const double> values);

/// Trapezoidal area under the curve y(x); x ascending, same size >= 2 (0 for fewer points).
double trapezoidArea(std::span<const double> x, std::span<const double> y);

}  // namespace utm::xai
