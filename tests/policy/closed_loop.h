// Test helper for fleet-controller tests: flies a fleet closed loop (sense, decide, advance)
// with one avoidance mode until every drone has landed, collided or timed out.
// Header-only; include as "tests/policy/closed_loop.h".
#pragma once

#include <functional>
#include <vector>

#include "policy/fleet_controller.h"

namespace utm::testing {

/// Configures `fleet` for `mode` (policy::configureFleet), flies it to the end with seed 1,
/// calls `after_step(fleet, state)` after every step and returns the run's metrics.
inline RunMetrics flyClosedLoop(
    const Fleet& fleet, policy::AvoidanceMode mode,
    const std::function<void(const Fleet&, const SimState&)>& after_step) {
  const Fleet f = policy::configureFleet(fleet, mode);
  FleetSim sim(f, 1);
  policy::FleetController c(f, mode);
  std::vector<int> actions(f.size(), 1);
  std::vector<Vec3> velocities(f.size(), Vec3::Zero());
  while (!sim.done()) {
    sim.sense();
    c.decide(sim, actions, velocities);
    sim.advance(actions, velocities);
    after_step(f, sim.state());
  }
  sim.finish();
  return sim.metrics().Summary();
}

}  // namespace utm::testing
