#include "policy/collision_guard.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {

CollisionGuard::CollisionGuard(const World& world, const ConflictParams& conflict,
                               double radius_factor) {
  if (!(radius_factor >= 1.0)) {
    throw std::invalid_argument("CollisionGuard: radius factor must be >= 1");
  }
  const SimParams& sim = world.sim;
  keep_out_m_ = radius_factor * conflict.collision_radius_m + sim.move_delta;
  const double step = std::max(sim.move_delta, sim.velocity.max_speed * sim.dt);
  reach_m_ = keep_out_m_ + sim.move_delta + step;
}

void CollisionGuard::index(const SimState& state, std::span<const std::uint8_t> flying) {
  grid_.Build(state.pos, flying, reach_m_ * (1.0 + 1e-6));
}

std::uint8_t CollisionGuard::allowedMoves(const World& world, const SimState& state, int self,
                                          std::vector<std::int32_t>& scratch) const {
  grid_.FindNeighbours(state.pos[self], reach_m_, &scratch);
  std::array<double, kNumActions> nearest;
  nearest.fill(std::numeric_limits<double>::infinity());
  bool any = false;
  std::array<Vec3, kNumActions> moves{};
  for (const std::int32_t j : scratch) {
    if (j == self) continue;
    if (!any) {
      moves = moveDisplacements(world, state, self);
      any = true;
    }
    const Vec3 ahead = state.pos[j] + state.vel[j] * world.sim.dt - state.pos[self];
    for (int a = 0; a < kNumActions; ++a) {
      nearest[a] = std::min(nearest[a], (moves[a] - ahead).norm());
    }
  }
  if (!any) return kAllMoves;
  std::uint8_t safe = 0;
  int farthest = 0;
  for (int a = 0; a < kNumActions; ++a) {
    if (nearest[a] > nearest[farthest]) farthest = a;
    if (nearest[a] >= keep_out_m_) safe |= static_cast<std::uint8_t>(1u << a);
  }
  return safe != 0 ? safe : static_cast<std::uint8_t>(1u << farthest);
}

int maskedArgmax(std::span<const float> logits, std::uint8_t allowed) {
  int best = -1;
  for (int a = 0; a < static_cast<int>(logits.size()) && a < 8; ++a) {
    if ((allowed >> a & 1u) != 0 && (best < 0 || logits[a] > logits[best])) best = a;
  }
  return best;
}

int CollisionGuard::act(const World& world, const SimState& state, int self,
                        std::span<const float> logits, std::vector<std::int32_t>& scratch) const {
  return maskedArgmax(logits, allowedMoves(world, state, self, scratch));
}

}  // namespace utm::policy
