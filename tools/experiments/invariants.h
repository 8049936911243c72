// Invariant checks of the scenario regression. Unlike goldens, their expected values do not
// come from the code's own output: they are facts of the paper or of any sane avoidance, so a
// golden regenerated after a bug cannot hide a violation.
//   phase1_landing    the scripted Phase 1 Hero (route follower, paper geometry) reaches its
//                     goal in 65 +- 2 steps (paper: climb steps 1-14, land steps 51-63, plus
//                     the descent into the goal radius);
//   partners_clear    no formation partners (Fleet::partner) ever collide in a corridor run;
//   mvp_not_worse     MVP has no more collisions than no avoidance on the same traffic (same
//                     corridor file and seed).
// The check functions are pure, so tests can feed them fabricated results.
#pragma once

#include <string>
#include <vector>

#include "policy/episode_runner.h"

namespace utm::experiments {

/// Outcome of one invariant on one case.
struct InvariantCheck {
  std::string name;    ///< "phase1_landing", "partners_clear" or "mvp_not_worse"
  bool pass = false;   ///< the invariant holds
  std::string detail;  ///< what was measured, e.g. "goal reached in 65 steps (63..67)"
};

/// Expected Phase 1 landing step of the scripted Hero and the allowed deviation [steps].
inline constexpr int kPhase1LandingSteps = 65;
inline constexpr int kPhase1LandingTolerance = 2;

/// phase1_landing: `episode` (a Phase 1 episode flown by scripted controllers) must end with
/// the Hero at its goal after kPhase1LandingSteps +- kPhase1LandingTolerance steps.
InvariantCheck checkPhase1Landing(const policy::EpisodeSummary& episode);

/// One collision between formation partners in a corridor run.
struct PartnerCollision {
  std::string mode;  ///< avoidance mode of the run ("mvp", "none", ...)
  int step = 0;      ///< fleet step of the collision, >= 0
  int a = 0, b = 0;  ///< the two fleet slots, a < b
};

/// partners_clear: passes when `collisions` (over every run of the case) is empty.
InvariantCheck checkPartnersClear(const std::vector<PartnerCollision>& collisions);

/// mvp_not_worse: passes when mvp_collisions <= none_collisions (both >= 0, collision events
/// of the MVP and no-avoidance runs of the same fleet and seed).
InvariantCheck checkMvpNotWorse(int mvp_collisions, int none_collisions);

}  // namespace utm::experiments
