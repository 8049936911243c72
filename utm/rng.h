// The simulator's random number generator. std::mt19937_64's output sequence is fixed by the
// C++ standard, but std::*_distribution results are not; the transforms here are our own so
// that the same seed gives the same numbers with any standard library.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace utm {

/// Seeded pseudo-random source: uniform and normal draws with portable transforms.
class Rng {
 public:
  /// Starts the stream from `seed` (any value).
  explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n >= 1.
  std::uint64_t below(std::uint64_t n) { return engine_() % n; }
  /// Standard normal draw (Marsaglia polar method).
  double normal();
  /// Normal draw with mean `mu` and standard deviation `sigma` >= 0.
  double normal(double mu, double sigma) { return mu + sigma * normal(); }
  /// Raw 64-bit output.
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Derives an independent stream seed from a base seed and a stream index (SplitMix64 mix),
/// so episode k of a run seeded s always draws the same numbers regardless of other episodes.
std::uint64_t deriveSeed(std::uint64_t base, std::uint64_t stream);

/// Counter-based draws: the number for (key, counter) is a pure function of both, so a stream
/// can be read in any order and streams of different keys are independent.
/// Uniform double in [0, 1) with 53 random bits.
double counterUniform(std::uint64_t key, std::uint64_t counter);
/// Standard normal draw (Box-Muller over two counter draws); its magnitude is at most
/// kCounterNormalMax.
double counterNormal(std::uint64_t key, std::uint64_t counter);

/// Largest |counterNormal|: its radius sqrt(-2 ln u) with u >= 2^-53 (the smallest non-zero
/// counterUniform) is at most sqrt(106 ln 2) = 8.5717 (rounded up).
inline constexpr double kCounterNormalMax = 8.571674348652906;

/// 64-bit FNV-1a hash of a string: a stable stream index for named things (drone ids).
std::uint64_t hashName(std::string_view name);

}  // namespace utm
