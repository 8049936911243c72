#include "policy/scripted_controllers.h"

#include <limits>

#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {

int closestAction(const World& world, const SimState& state, int self, const Vec3& target) {
  const ActionFrame frame =
      makeActionFrame(referenceDirection(world, state, self), state.heading[self]);
  const auto moves = actionDisplacements(frame, world.sim.move_delta);
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < kNumActions; ++a) {
    const double d = (state.pos[self] + moves[a] - target).squaredNorm();
    if (d < best_d - 1e-12) {
      best_d = d;
      best = a;
    }
  }
  return best;
}

int RouteFollower::act(const World& world, const SimState& state, int self, Rng& /*rng*/) {
  const AgentSpec& spec = world.agents[self];
  const Vec3 target = spec.route.empty() ? spec.goal : spec.route[state.waypoint[self]];
  return closestAction(world, state, self, target);
}

int PursuitInterceptor::act(const World& world, const SimState& state, int self, Rng& /*rng*/) {
  const int h = world.adversaryTarget(self);  // the Hero in the template
  const Vec3 target = (h >= 0 && state.flying(h)) ? Vec3(state.pos[h] + lead_time_s_ * state.vel[h])
                                                  : world.rules.target_zone;
  return closestAction(world, state, self, target);
}

}  // namespace utm::policy
