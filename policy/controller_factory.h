// Builds one controller per drone from a scenario's agent declarations.
#pragma once

#include <memory>
#include <vector>

#include "policy/controller.h"
#include "scenarios/scenario.pb.h"
#include "utm/world.h"

namespace utm::policy {

/// Controllers for every agent of `scenario` (same order as World::agents). Agents without a
/// controller get the route follower (Hero/Friend) or the pursuit interceptor (Adversary).
/// Policy checkpoints are loaded once per distinct path. Throws std::runtime_error (with the
/// checkpoint path) when a checkpoint cannot be loaded or does not fit its agent's role, and
/// (with the agent id) when a reference_evader is given to an ADVERSARY or has out-of-range
/// parameters (scenario files are checked earlier, with a location, by the loader); throws
/// std::invalid_argument (requireMlpPolicy) for a set-network (fleet) checkpoint.
std::vector<std::unique_ptr<Controller>> makeControllers(const scenario::Scenario& scenario,
                                                         const World& world);

/// Raw pointers to `owned`, for runEpisode.
std::vector<Controller*> rawPointers(const std::vector<std::unique_ptr<Controller>>& owned);

}  // namespace utm::policy
