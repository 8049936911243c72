#include "xai/sampling.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace utm::xai {

std::uint64_t uniformIndex(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % n;  // accept [0, limit) for an unbiased modulus
  std::uint64_t r = rng();
  while (r >= limit) r = rng();
  return r % n;
}

std::vector<int> randomPermutation(int n, std::uint64_t seed) {
  std::vector<int> p(std::max(n, 0));
  std::iota(p.begin(), p.end(), 0);
  std::mt19937_64 rng(seed);
  shuffleInPlace(p, rng);
  return p;
}

std::vector<int> sampleIndices(int n, int k, std::uint64_t seed) {
  if (k >= n) {
    std::vector<int> all(std::max(n, 0));
    std::iota(all.begin(), all.end(), 0);
    return all;
  }
  std::vector<int> p = randomPermutation(n, seed);
  p.resize(std::max(k, 0));
  std::sort(p.begin(), p.end());
  return p;
}

}  // namespace utm::xai
