// A non-learned reference evader for the Hero of the three-agent game: the yardstick of what
// the paper's six actions achieve against an interceptor of equal speed.
//
// Algorithm. Each decision is a depth-limited minimax search with alpha-beta pruning over a
// light forward model of two drones, the evader (`self`) and the nearest flying Adversary. One
// ply is one simulation step: the evader picks one of its six actions, then the Adversary picks
// the worst of its six for the evader, both moves computed from the same pre-step state as in
// utm::step. Letting the Adversary answer a known evader move is the conservative order of the
// simultaneous game (its value is a lower bound of the real step's). The model follows the
// engine's rules for these two drones:
//   - frames: utm::makeActionFrame of the reference direction (evader: its next route waypoint,
//     as utm::referenceDirection; Adversary: toward the evader), utm::actionDisplacements of
//     sim.move_delta, moves clamped to the airspace, headings updated as the engine does;
//   - loss: a swept closest approach (utm/closest_approach.h) below sim.collision_radius to the
//     Adversary, the same to any other flying Hero/Friend the evader can collide with (assumed
//     to keep its current velocity), or an evader move segment touching an obstacle
//     (World::obstacles, or the clearance map's octomap cells);
//   - win: the evader lands (last route leg, within sim.goal_radius of its goal) without a loss
//     in the same step; waypoints advance with utm::advanceWaypoint as in the engine.
// Terminal values are +-kTerminal shifted by the ply (earlier wins and later losses preferred).
// At the horizon a leaf scores
//   value = -L - w * (max(0, m - d)^2 + max(0, m - c)^2)
// with L the evader's remaining route length [m] (utm::remainingRouteLength), d the
// evader-Adversary distance at the leaf [m], c the evader's room to the airspace's side walls
// and ceiling [m] (a chased drone pinned at a wall is caught), m = safety_margin_m and
// w = separation_weight [1/m]: route progress, with quadratic penalties for letting the
// Adversary, or a wall, inside the margin.
// Ties go to the lowest action index (children are searched in index order and only a strictly
// better value replaces the best). No randomness; it reads the true state (no GPS noise), like
// the scripted controllers.
//
// Assumptions and limits: the Adversary is worst-case within the horizon (it need not be the
// real one's policy), chases the evader (for a Friend under ALL_PAIRS that is pessimistic: the
// real Adversary chases the Hero), and keeps its pass state (no deactivation or repositioning
// inside the search); beyond `depth` steps nothing is seen, and a deeper worst-case search is
// more cautious, not better (docs/reference-evader.md). Only the nearest flying Adversary that
// can collide with the evader under sim.collision_scope is modelled; without one (no flying
// Adversary, or a Friend under HERO_PAIRS) the evader flies exactly as RouteFollower.
//
// Cost per decision (Release, CPU time on the project's shared 2-core machine, the template in
// cruise with the Adversary 6 m ahead; tests/bench/reference_evader_bench.cc): depth 1 1.3 us,
// 2 10 us, 3 (default) 62 us, 4 0.51 ms, 5 4.3 ms; about x8 per ply after pruning.
#pragma once

#include "policy/controller.h"

namespace utm::policy {

/// Tuning of the reference evader (defaults: scenarios/scenario.proto, message ReferenceEvader).
struct ReferenceEvaderParams {
  /// Search horizon [plies = simulation steps], in [1, kMaxDepth]. Leaves grow as 36^depth
  /// before pruning.
  int depth = 3;
  /// Separation below which a leaf is penalised [m], > 0.
  double safety_margin_m = 4.0;
  /// Weight of the squared margin shortfall against metres of route [1/m], >= 0.
  double separation_weight = 0.5;

  /// Largest accepted depth.
  static constexpr int kMaxDepth = 6;
};

/// Hero/Friend controller: minimax evasion of the nearest Adversary along the nominal route.
class ReferenceEvader final : public Controller {
 public:
  /// Throws std::invalid_argument (naming the value) when a parameter is out of its range.
  explicit ReferenceEvader(const ReferenceEvaderParams& params = {});
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

  /// The parameters in use.
  const ReferenceEvaderParams& params() const { return params_; }

 private:
  ReferenceEvaderParams params_;
};

}  // namespace utm::policy
