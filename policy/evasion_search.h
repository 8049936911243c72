// The reference evader's worst-case search (policy/reference_evader.h flies its best action;
// policy/evasion_shield.h uses it to veto a learned policy's unsafe actions).
//
// Algorithm. A decision is a depth-limited minimax search with alpha-beta pruning over a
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
#pragma once

#include <array>
#include <vector>

#include "utm/actions.h"
#include "utm/sim_state.h"
#include "utm/world.h"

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

/// Checks the ranges of `params`; throws std::invalid_argument naming the value.
void checkEvasionParams(const ReferenceEvaderParams& params);

/// Nearest flying Adversary that can collide with `self` under the collision scope (a Friend
/// under HERO_PAIRS cannot), -1 if none.
int nearestThreat(const World& world, const SimState& state, int self);

/// One decision's search for drone `self` against `adversary` (a flying Adversary index). Holds
/// references to `world`, `state` and `params`: use it within the decision.
class EvasionSearch {
 public:
  EvasionSearch(const World& world, const SimState& state, int self, int adversary,
                const ReferenceEvaderParams& params);

  /// The root's best action (lowest index among equal values).
  int bestAction();

  /// Actions whose worst-case value is at least the best action's minus `slack` (slack >= 0, in
  /// the leaf's units: metres of route). The best action is always in the set; slack 0 keeps
  /// the actions of equal best value, a large slack keeps every action that is not a forced
  /// loss where another action is not.
  std::array<bool, kNumActions> nearBest(double slack);

 private:
  struct Node {
    Vec3 pos;          // evader position [m]
    Vec3 heading;      // evader horizontal unit heading
    int waypoint = 0;  // evader's next route waypoint
    Vec3 adv;          // Adversary position [m]
    Vec3 adv_heading;  // Adversary horizontal unit heading
  };
  // Another cooperative drone the evader can collide with, flying on at constant velocity.
  struct Traffic {
    Vec3 pos;   // position at the decision [m]
    Vec3 move;  // displacement per step [m]
  };

  // The evader's six moves and the Adversary's six replies from node `n`.
  struct MoveSets {
    std::array<Vec3, kNumActions> moves, replies;
  };
  MoveSets moveSets(const Node& n) const;
  Vec3 clamp(const Vec3& p) const;
  bool evaderCrashes(const Vec3& a, const Vec3& b, int ply) const;
  double leaf(const Node& n) const;
  double maxValue(const Node& n, int ply, double alpha, double beta, int* best);
  double minValue(const Node& n, const Vec3& end, const std::array<Vec3, kNumActions>& replies,
                  int ply, double alpha, double beta);
  // Value of root action `a` searched with the window (alpha, +inf).
  double rootActionValue(int a, double alpha);

  const World& world_;
  const AgentSpec& spec_;
  const ReferenceEvaderParams& params_;
  Node root_;
  std::vector<Traffic> traffic_;
};

}  // namespace utm::policy
