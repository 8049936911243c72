// Scripted controllers that make the simulator useful before any learning. Both are greedy
// one-step planners over the six discrete actions (utm/actions.h): they pick the action whose
// displacement ends closest to a target point (ties: the lowest action index). They read the
// true state (no sensor noise).
#pragma once

#include "policy/controller.h"

namespace utm::policy {

/// Hero/Friend: flies the nominal route, target = the next route waypoint. With the paper's
/// template it climbs vertically to 10.5 m in 14 steps, cruises and lands vertically.
class RouteFollower final : public Controller {
 public:
  int act(const World& world, const SimState& state, int self, Rng& rng) override;
};

/// Adversary: intercepts the Hero, target = Hero position + Hero velocity * lead_time
/// (pure pursuit for lead_time 0). Without a flying Hero it heads for the target zone.
class PursuitInterceptor final : public Controller {
 public:
  /// `lead_time_s` >= 0 [s].
  explicit PursuitInterceptor(double lead_time_s = 0.5) : lead_time_s_(lead_time_s) {}
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

 private:
  double lead_time_s_;
};

/// The action of drone `self` whose displacement ends closest to `target` (ties: lowest index).
int closestAction(const World& world, const SimState& state, int self, const Vec3& target);

}  // namespace utm::policy
