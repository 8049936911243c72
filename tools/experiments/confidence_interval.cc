#include "tools/experiments/confidence_interval.h"

#include <boost/math/distributions/students_t.hpp>
#include <stdexcept>
#include <string>

namespace utm::experiments {

double studentTQuantile(double p, int df) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("t quantile: p must be in (0, 1)");
  if (df < 1) throw std::invalid_argument("t quantile: df " + std::to_string(df) + " < 1");
  return boost::math::quantile(boost::math::students_t_distribution<double>(df), p);
}

MeanInterval meanInterval(std::span<const double> samples) {
  MeanInterval r;
  r.n = static_cast<int>(samples.size());
  if (samples.empty()) return r;
  double sum = 0.0;
  for (const double v : samples) {
    if (!std::isfinite(v)) return r;
    sum += v;
  }
  r.mean = sum / r.n;
  if (r.n < 2) return r;
  double ss = 0.0;
  for (const double v : samples) ss += (v - r.mean) * (v - r.mean);
  const double half = studentTQuantile(0.975, r.n - 1) * std::sqrt(ss / (r.n - 1) / r.n);
  r.lo = r.mean - half;
  r.hi = r.mean + half;
  return r;
}

}  // namespace utm::experiments
