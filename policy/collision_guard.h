// One-step collision guard for drones flying the six moves: masks the moves that would end
// next to another drone, and lets the controller's own preference choose among the rest.
//
// Each drone j flying within reach is predicted one step ahead at its current velocity,
// p_j + v_j dt; a move m of drone i is unsafe when p_i + m ends closer than the keep-out
// radius to any such prediction. The keep-out is radius_factor x collision radius + one move:
// both drones move at once, so j may close by one more move than predicted in the same step.
// Among the safe moves the drone flies the one with the highest logit; when no move is safe it
// flies the one whose nearest prediction is farthest away. Without a drone in reach the guard
// changes nothing (the plain argmax).
//
// The guard sees every flying drone, the formation partner included. Formation partners fly
// 3 m apart (CorridorMix::formation_offset_m), two moves from a collision at the default 1.5 m
// radius; the fleet policy sees its partner only in its own block, and unguarded it hit it in
// 72 of its 150 collisions on corridor_high at 400 flights (2 seeds; MVP: 1 of 73).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "utm/actions.h"
#include "utm/conflict_detector.h"
#include "utm/sim_state.h"
#include "utm/spatial_grid.h"
#include "utm/world.h"

namespace utm::policy {

/// Index of the largest logit among the moves whose bit is set in `allowed` (bit a = action a;
/// ties to the lower index, as policy::argmax); -1 when no bit of logits.size() actions is set.
int maskedArgmax(std::span<const float> logits, std::uint8_t allowed);

/// The guard of one fleet: its radii, and the spatial index of the flying drones it queries.
class CollisionGuard {
 public:
  /// Keep-out radius_factor (>= 1) x conflict.collision_radius_m + world.sim.move_delta [m]
  /// (2.4 m at the defaults 1.1, 1.5 m, 0.75 m). Throws std::invalid_argument for
  /// radius_factor < 1.
  CollisionGuard(const World& world, const ConflictParams& conflict, double radius_factor = 1.1);

  /// Keep-out radius [m] around each predicted drone.
  double keepOut() const { return keep_out_m_; }
  /// Search radius [m]: keep-out + one move + the farthest a drone flies in one step (the
  /// larger of move_delta and the velocity envelope's max_speed x dt).
  double reach() const { return reach_m_; }

  /// Indexes the drones flying in `state` (call once per step, before act()).
  void index(const SimState& state, std::span<const std::uint8_t> flying);

  /// The moves flying drone `self` may fly, bit a for action a (kAllMoves without a drone in
  /// reach): its safe moves, or when none is safe the one whose nearest predicted drone is
  /// farthest (see the file comment). Never 0. `scratch` is the caller's (one per thread:
  /// concurrent calls are safe after index()).
  std::uint8_t allowedMoves(const World& world, const SimState& state, int self,
                            std::vector<std::int32_t>& scratch) const;

  /// Guarded action of flying drone `self`: maskedArgmax of `logits` (kNumActions entries)
  /// over allowedMoves.
  int act(const World& world, const SimState& state, int self, std::span<const float> logits,
          std::vector<std::int32_t>& scratch) const;

  /// Every move allowed (bits 0..kNumActions-1).
  static constexpr std::uint8_t kAllMoves = (1u << kNumActions) - 1;

 private:
  double keep_out_m_;
  double reach_m_;
  SpatialGrid grid_;
};

}  // namespace utm::policy
