// Student t confidence intervals of a mean over independent runs (seeds), for the density
// sweep (tools/experiments/sweep.h).
#pragma once

#include <cmath>
#include <span>

namespace utm::experiments {

/// Mean of n samples with its two-sided 95 % Student t interval.
struct MeanInterval {
  double mean = NAN;  ///< sample mean; NaN without samples or when a sample is not finite
  /// mean -+ t_{0.975, n-1} * s / sqrt(n) (s = sample standard deviation); NaN when n < 2 or
  /// the mean is NaN.
  double lo = NAN, hi = NAN;
  int n = 0;  ///< number of samples
};

/// Quantile t_{p, df} of Student's t distribution (Boost.Math); p in (0, 1), df >= 1.
/// Throws std::invalid_argument outside those ranges.
double studentTQuantile(double p, int df);

/// Mean and 95 % interval of `samples`. A non-finite sample makes mean, lo and hi NaN (the
/// run's metric was undefined, so is the average).
MeanInterval meanInterval(std::span<const double> samples);

}  // namespace utm::experiments
