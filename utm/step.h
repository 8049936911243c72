// The one simulation engine: every scenario, the paper's three-agent template and corridor
// fleets alike, advances through step(). The World says which rules apply (collision scope,
// adversary pass rules, whether a Hero decides the episode); there is no second code path.
// Exact semantics: docs/simulation.md.
#pragma once

#include <array>
#include <span>

#include "utm/actions.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// Events of one step, for rewards and logging.
struct StepEvents {
  bool pass_completed = false;          ///< an adversary left the pass radius after a dip inside it
  bool adversary_repositioned = false;  ///< persistent mode: moved to the Hero's path
  bool adversary_deactivated = false;   ///< passes used up, target gone or expired
  int geofence_hits = 0;                ///< moves clamped at the airspace boundary this step
  int collisions = 0;                   ///< drone pairs that collided (state.contacts.size())
};

/// Reference direction of drone `i` (not normalised) in `state`: toward its next waypoint
/// (Hero/Friend) or toward the drone it chases, World::adversaryTarget(i) (Adversary: the Hero
/// in the template, AgentSpec::target for fleet interceptors). Without a flying target: toward
/// the adversary's next route point when it has a route (fleet interceptors: their encounter
/// point), else toward rules.target_zone.
Vec3 referenceDirection(const World& world, const SimState& state, int i);

/// The displacements [m] of drone i's six discrete moves in `state`, indexed by action: the
/// frame step() moves a discrete drone in (referenceDirection and the drone's heading,
/// world.sim.move_delta).
std::array<Vec3, kNumActions> moveDisplacements(const World& world, const SimState& state, int i);

/// True when the move segment [a, b] [m] touches an obstacle: a declared one
/// (World::obstacles) or, when World::octomap_obstacles, an occupied cell of the clearance map
/// (tested at points spaced at most half a voxel apart along the segment). The obstacle test of
/// step()'s swept collisions.
bool segmentHitsObstacle(const World& world, const Vec3& a, const Vec3& b);

/// Advances `state` by one step of world.sim.dt. Drones with ActionMode::kDiscrete take
/// `actions[i]` (0..5; missing or out-of-range entries count as forward-level); drones with
/// ActionMode::kVelocity take the commanded velocity `velocities[i]` [m/s] (missing or
/// non-finite entries command a hover), bounded by utm::boundedVelocity with
/// world.sim.velocity. Entries of drones that are not flying are ignored. Does nothing once
/// state.outcome != kRunning. Never throws.
///
/// Phases, each reading only the state left by the one before (so the order of the drones in
/// the World changes nothing):
///  1. Moves. Every flying drone's displacement is computed from the pre-step state (its action
///     frame faces its reference direction at the start of the step; a velocity-commanded
///     drone's envelope starts from its velocity over the last step), then all drones move at
///     once. A move leaving the airspace is clamped to it (a geofence hit); velocity = move / dt.
///  2. Swept collisions. A drone whose move segment touches an obstacle crashes. Every pair of
///     drones flying at the start of the step within sim.collision_scope whose closest approach
///     during the step (both moving along their segments at constant speed, utm/closest_approach)
///     is below sim.collision_radius crashes (state.contacts lists the pairs). The Hero's
///     minimum separations to Adversaries and Friends use the same closest approach.
///  3. Routes. Drones that are still flying advance their next waypoint; a drone with a route
///     on its last leg within sim.goal_radius of its goal lands (the Hero: the episode's goal).
///  4. Adversaries. Pass bookkeeping against their target at the end-of-step positions (passes,
///     deactivation, persistent repositioning); an adversary whose target no longer flies or
///     whose AgentSpec::expire_step has come deactivates.
///  5. Outcome (World::hero >= 0 only): a crashed Hero ends the episode as a collision
///     (obstacle first, else the closest colliding drone's role); a landed Hero as a goal.
///  6. Time. step += 1; timeout at sim.max_steps (Hero episodes); scheduled drones whose
///     AgentSpec::depart_step (> 0) has come take off; GPS errors are redrawn for flying drones.
StepEvents step(const World& world, SimState& state, std::span<const int> actions,
                std::span<const Vec3> velocities = {}) noexcept;

}  // namespace utm
