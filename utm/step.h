// The one way time moves: apply one action per drone and advance the episode by dt.
#pragma once

#include <span>

#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// Events of one step, for rewards and logging.
struct StepEvents {
  bool pass_completed = false;          ///< an adversary left the pass radius after a dip inside it
  bool adversary_repositioned = false;  ///< persistent mode: moved to the Hero's path
  bool adversary_deactivated = false;   ///< passes used up
  int geofence_hits = 0;                ///< moves clamped at the airspace boundary this step
};

/// Reference direction of drone `i` (not normalised): toward its next waypoint (Hero/Friend) or
/// toward the drone it chases, World::adversaryTarget(i) (Adversary: the Hero in the template,
/// AgentSpec::target for fleet interceptors). Without a flying target: toward the adversary's
/// next route point when it has a route (fleet interceptors: their encounter point), else
/// toward rules.target_zone.
Vec3 referenceDirection(const World& world, const SimState& state, int i);

/// Moves flying drone `i` by `action` (out-of-range: forward-level) for one step: clamps the
/// move to the airspace (counting a geofence hit in `state` and `events`), updates velocity,
/// heading and flown length, and marks the drone kCrashed when it ends inside an obstacle.
/// The building block of step() and of fleet steps. Never throws.
void moveDrone(const World& world, SimState& state, int i, int action, StepEvents& events) noexcept;

/// Adversary passes are counted against the adversary's target (World::adversaryTarget: the
/// Hero in the template). Persistent adversaries reposition to reposition_fraction of the
/// target's remaining route after each pass; when that point lies inside the pass radius of the
/// target (end of the route) the adversary deactivates instead.
/// Advances `state` by one step of world.sim.dt with `actions[i]` (0..5) for every drone i;
/// entries of drones that are not flying are ignored, out-of-range actions count as
/// forward-level. Order within a step: move every flying drone (clamped to the airspace, each
/// clamp a geofence hit; entering an obstacle crashes it), advance waypoints, land Friends that
/// reach their goal, adversary pass bookkeeping (deactivation / repositioning), Hero collision
/// checks (adversary, friend, obstacle), Hero goal check, timeout, next GPS errors.
/// Does nothing once state.outcome != kRunning. Never throws.
StepEvents step(const World& world, SimState& state, std::span<const int> actions) noexcept;

}  // namespace utm
