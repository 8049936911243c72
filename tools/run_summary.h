// The summary of a three-agent run as `utm run --json` prints it (and the Python module's
// Env.summary() returns it): the Table I rates and the separation figures over the episodes.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "policy/episode_stats.h"
#include "utm/world.h"

namespace utm::tools {

/// {"scenario", "seed" (the base seed), "episodes", "goals", "collisions", "timeouts", the three
/// rates, the collisions by kind, "evasion_rate", the minimum separations [m] (null when no
/// drone of that kind was present), "mean_steps", "geofence_violations", "adversary_passes"}.
nlohmann::ordered_json runSummaryJson(const World& world, std::uint64_t seed,
                                      const policy::EpisodeStats& stats);

}  // namespace utm::tools
