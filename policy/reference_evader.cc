#include "policy/reference_evader.h"

#include "policy/scripted_controllers.h"

namespace utm::policy {

ReferenceEvader::ReferenceEvader(const ReferenceEvaderParams& params) : params_(params) {
  checkEvasionParams(params);
}

int ReferenceEvader::act(const World& world, const SimState& state, int self, Rng& rng) {
  const int adversary = nearestThreat(world, state, self);
  if (adversary < 0) return RouteFollower().act(world, state, self, rng);
  return EvasionSearch(world, state, self, adversary, params_).bestAction();
}

}  // namespace utm::policy
