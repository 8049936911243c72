// The controller interface: whatever chooses a drone's discrete action each step (scripted
// route follower, pursuit interceptor, trained policy, baseline avoidance).
#pragma once

#include "utm/rng.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::policy {

/// Chooses one drone's action. Implementations may keep scratch buffers (one instance per
/// thread) but no episode state: everything they need is in (World, SimState).
class Controller {
 public:
  virtual ~Controller() = default;
  /// Action index in [0, 6) for flying drone `self`. `rng` is the controller's own seeded
  /// stream (used only by stochastic controllers).
  virtual int act(const World& world, const SimState& state, int self, Rng& rng) = 0;
};

}  // namespace utm::policy
