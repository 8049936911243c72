#include "tools/experiments/invariants.h"

#include <fmt/format.h>

#include <cstdlib>

namespace utm::experiments {

InvariantCheck checkPhase1Landing(const policy::EpisodeSummary& episode) {
  InvariantCheck c;
  c.name = "phase1_landing";
  const bool landed = episode.outcome == EpisodeStatus::kGoalReached;
  c.pass = landed && std::abs(episode.steps - kPhase1LandingSteps) <= kPhase1LandingTolerance;
  c.detail = fmt::format("{} after {} steps (want goal in {}..{})",
                         landed ? "goal reached" : "goal not reached", episode.steps,
                         kPhase1LandingSteps - kPhase1LandingTolerance,
                         kPhase1LandingSteps + kPhase1LandingTolerance);
  return c;
}

InvariantCheck checkPartnersClear(const std::vector<PartnerCollision>& collisions) {
  InvariantCheck c;
  c.name = "partners_clear";
  c.pass = collisions.empty();
  if (c.pass) {
    c.detail = "no formation partners collided";
  } else {
    const PartnerCollision& p = collisions.front();
    c.detail = fmt::format("{} partner collision(s), first: {} slots {} and {} at step {}",
                           collisions.size(), p.mode, p.a, p.b, p.step);
  }
  return c;
}

InvariantCheck checkMvpNotWorse(int mvp_collisions, int none_collisions) {
  InvariantCheck c;
  c.name = "mvp_not_worse";
  c.pass = mvp_collisions <= none_collisions;
  c.detail = fmt::format("collisions: mvp {} {} none {}", mvp_collisions, c.pass ? "<=" : ">",
                         none_collisions);
  return c;
}

}  // namespace utm::experiments
