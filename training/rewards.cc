#include "training/rewards.h"

#include <cmath>

#include "utm/feature_schema.h"
#include "utm/observation.h"
#include "utm/route_progress.h"

namespace utm::training {

const char* phaseName(Phase p) {
  switch (p) {
    case Phase::kPhase1:
      return "1";
    case Phase::kPhase2:
      return "2";
    case Phase::kScenario1:
      return "s1";
    case Phase::kScenario2:
      return "s2";
    case Phase::kCorridor:
      return "corridor";
  }
  return "?";
}

RewardMemo rewardMemo(const World& world, const SimState& s) {
  RewardMemo m;
  const int h = world.hero;
  if (h < 0) return m;
  m.hero_remaining = remainingRouteLength(world.agents[h], s.waypoint[h], s.pos[h]);
  if (world.adversary >= 0) m.adv_distance = (s.pos[world.adversary] - s.pos[h]).norm();
  return m;
}

namespace {

double heroReward(Phase phase, const RewardConfig& c, const World& world, const RewardMemo& before,
                  const SimState& s) {
  const int h = world.hero;
  const AgentSpec& hero = world.agents[h];
  const double remaining = remainingRouteLength(hero, s.waypoint[h], s.pos[h]);
  double r = c.progress_per_m * (before.hero_remaining - remaining);
  if (phase == Phase::kPhase1) {
    r += 1.0 / ((s.pos[h] - hero.goal).norm() + 1.0) - c.p1_step_penalty;
    if (s.outcome == EpisodeStatus::kGoalReached) {
      r += c.p1_goal + c.p1_speed_bonus * (world.sim.max_steps - s.step);
    } else if (s.outcome == EpisodeStatus::kTimeout && c.time_observed) {
      r += c.p1_timeout;
    } else if (s.outcome == EpisodeStatus::kCollision) {
      r += c.p1_collision;
    }
    return r;
  }
  r += c.p3_survival;
  if (s.outcome == EpisodeStatus::kGoalReached) r += c.p3_goal;
  if (s.outcome == EpisodeStatus::kCollision) r += c.p3_collision;
  const int a = world.adversary;
  if (a >= 0 && s.flying(a) && s.outcome == EpisodeStatus::kRunning) {
    const double d = (s.pos[a] - s.pos[h]).norm();
    const double range = world.sim.separation_shaping;
    const bool suppressed = phase == Phase::kScenario2 && onRemainingRoute(world, s, h, s.pos[a]);
    if (d < range && !suppressed) r -= c.separation_weight * (1.0 - d / range);
  }
  return r;
}

double adversaryReward(const RewardConfig& c, const World& world, const RewardMemo& before,
                       const SimState& s) {
  const int h = world.hero;
  const int a = world.adversary;
  const double d = (s.pos[a] - s.pos[h]).norm();
  double r = c.progress_per_m * (before.adv_distance - d) + 1.0 / (d + 1.0);
  if (s.outcome == EpisodeStatus::kCollision && s.collision == CollisionKind::kAdversary) {
    r += c.p2_collision;
    if (std::abs(s.pos[h].z() - world.sim.cruise_altitude) <= kCruiseZoneHalfHeight) {
      r += c.p2_cruise_bonus;
    }
  } else if (s.outcome == EpisodeStatus::kGoalReached) {
    r += c.p2_hero_goal;
  } else if (s.outcome == EpisodeStatus::kTimeout && c.time_observed) {
    r += c.p2_timeout;
  }
  return r;
}

}  // namespace

double stepReward(Phase phase, const RewardConfig& cfg, const World& world,
                  const RewardMemo& before, const SimState& state) {
  if (phase == Phase::kPhase2) return adversaryReward(cfg, world, before, state);
  return heroReward(phase, cfg, world, before, state);
}

}  // namespace utm::training
