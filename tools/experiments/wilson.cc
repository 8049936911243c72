#include "tools/experiments/wilson.h"

#include <algorithm>
#include <cmath>

namespace utm::experiments {

RateInterval wilsonInterval(long successes, long trials, double z) {
  if (trials <= 0) return {0.0, 0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  // At 0 or n successes the bound is exactly 0 or 1 (the formula leaves rounding residue).
  const double lo = successes <= 0 ? 0.0 : std::max(0.0, centre - half);
  const double hi = successes >= trials ? 1.0 : std::min(1.0, centre + half);
  return {p, lo, hi};
}

}  // namespace utm::experiments
