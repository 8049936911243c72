// Per-phase rewards of the paper's section III.C, as documented constants and pure functions
// of the state before and after a step.
//
// Progress. The paper rewards "horizontal distance progress" toward the goal. Our Hero follows a
// nominal takeoff-cruise-landing route, so progress is measured along that route: the decrease
// of the remaining route length (SimState -> route_progress.h). On the cruise leg this is the
// paper's horizontal progress; on the vertical takeoff/landing legs it rewards climbing and
// descending, which is how a route-following Hero learns "takeoff, cruise, landing" in order.
//
// Phase 1 (Hero, goal seeking):   10 * progress + 1 / (d_goal + 1) - 0.05 per step;
//                                 goal: +200 + 5 * remaining steps; timeout: -20 (only when the
//                                 time to go is observed, RewardConfig::time_observed);
//                                 collision (friend / obstacle; not specified by the paper): -20.
// Phase 2 (Adversary):            10 * (d_prev - d_now) + 1 / (d_now + 1) per step (d = distance
//                                 to the Hero); collision with the Hero: +200, +100 more when the
//                                 Hero is in the cruise zone; Hero reaches its goal: -50;
//                                 timeout: -20 (only when the time to go is observed).
// Phase 3 (Hero, S1 and S2):      10 * progress + 0.5 survival per step; goal +500; collision
//                                 -300; separation shaping while the adversary is within
//                                 separation_shaping (10 m): -separation_weight * (1 - d / 10 m)
//                                 per step. In Scenario 2 the shaping is suppressed while the
//                                 adversary lies on the Hero's remaining route (threat_on_path),
//                                 so the Hero is not paid to retreat from its own path.
#pragma once

#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::training {

/// Which curriculum phase an environment trains. kCorridor is our extension after the paper's
/// four (training/corridor_env.h, with its own rewards); UtmEnv rejects it.
enum class Phase { kPhase1, kPhase2, kScenario1, kScenario2, kCorridor };

/// Short name used on the command line and in file names: "1", "2", "s1", "s2", "corridor".
const char* phaseName(Phase p);

/// Reward constants (defaults: the paper's values; separation_weight is ours, the paper gives
/// none).
struct RewardConfig {
  double progress_per_m = 10.0;    ///< all phases [1/m]
  double p1_step_penalty = 0.05;   ///< Phase 1 time penalty per step
  double p1_goal = 200.0;          ///< Phase 1 goal bonus
  double p1_speed_bonus = 5.0;     ///< Phase 1, per remaining step at the goal
  double p1_timeout = -20.0;       ///< Phase 1 timeout penalty
  double p1_collision = -20.0;     ///< Phase 1 collision penalty (our choice)
  double p2_collision = 200.0;     ///< Phase 2 adversary collision bonus
  double p2_cruise_bonus = 100.0;  ///< Phase 2 extra when the Hero is in the cruise zone
  double p2_hero_goal = -50.0;     ///< Phase 2 Hero reached its goal
  double p2_timeout = -20.0;       ///< Phase 2 timeout
  double p3_goal = 500.0;          ///< Phase 3 goal
  double p3_collision = -300.0;    ///< Phase 3 collision
  double p3_survival = 0.5;        ///< Phase 3 per step
  double separation_weight = 2.0;  ///< Phase 3 shaping scale per step
  /// The learner observes its time to go (ego layout): the step limit is then a terminal state
  /// carrying the timeout penalties. Without it (the paper's layout) a timeout is a time-limit
  /// truncation and carries no penalty (UtmEnv sets this from the layout).
  bool time_observed = false;
};

/// What the reward needs from the state before a step (Hero-centred).
struct RewardMemo {
  double hero_remaining = 0.0;  ///< remaining route length of the Hero [m]
  double adv_distance = 0.0;    ///< Hero-Adversary distance [m] (0 when absent)
};

/// Snapshot of the quantities the rewards difference across a step.
RewardMemo rewardMemo(const World& world, const SimState& state);

/// Reward of the learning agent (Hero in phases 1, s1, s2; Adversary in phase 2) for the step
/// that led from `before` to `state`.
double stepReward(Phase phase, const RewardConfig& cfg, const World& world,
                  const RewardMemo& before, const SimState& state);

}  // namespace utm::training
