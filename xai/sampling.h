// Seeded, platform-independent sampling helpers (std::shuffle and std::uniform_int_distribution
// are implementation-defined, so the same seed would give different results across stdlibs).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace utm::xai {

/// Uniform integer in [0, n) from `rng` (n >= 1), by rejection sampling (unbiased).
std::uint64_t uniformIndex(std::mt19937_64& rng, std::uint64_t n);

/// Fisher-Yates shuffle of `v` driven by `rng`.
template <typename T>
void shuffleInPlace(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(uniformIndex(rng, i));
    std::swap(v[i - 1], v[j]);
  }
}

/// Random permutation of 0..n-1 (n >= 0) from `seed`.
std::vector<int> randomPermutation(int n, std::uint64_t seed);

/// `k` distinct indices from 0..n-1 in ascending order, drawn uniformly with `seed`; all n
/// indices when k >= n (k >= 0).
std::vector<int> sampleIndices(int n, int k, std::uint64_t seed);

}  // namespace utm::xai
