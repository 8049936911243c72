#include "policy/evasion_shield.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "policy/categorical.h"

namespace utm::policy {

void checkShieldParams(const EvasionShieldParams& params) {
  checkEvasionParams(params.search);
  if (!(params.slack >= 0.0) || !std::isfinite(params.slack)) {
    throw std::invalid_argument(
        fmt::format("evasion shield slack = {}: must be >= 0 and finite", params.slack));
  }
}

int shieldedAction(const World& world, const SimState& state, int self,
                   std::span<const float> logits, const EvasionShieldParams& params, bool greedy,
                   Rng& rng) {
  const int adversary = nearestThreat(world, state, self);
  if (adversary < 0) return greedy ? argmax<float>(logits) : sample<float>(logits, rng);
  const std::array<bool, kNumActions> keep =
      EvasionSearch(world, state, self, adversary, params.search).nearBest(params.slack);
  std::array<float, kNumActions> masked;
  for (int a = 0; a < kNumActions; ++a) {
    masked[a] = keep[a] ? logits[a] : -std::numeric_limits<float>::infinity();
  }
  const std::span<const float> view(masked);
  const int best = argmax<float>(view);
  if (greedy) return best;
  const int drawn = sample<float>(view, rng);
  // Inverse-CDF rounding can leave the draw on the last action; never fly a vetoed one.
  return keep[drawn] ? drawn : best;
}

}  // namespace utm::policy
