// A corridor scenario file made ready to fly as one fleet (`utm serve CORRIDOR`): the fleet the
// corridor manager generates for a seed and the trained policies its controllers need.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "policy/actor.h"
#include "policy/fleet_controller.h"
#include "tools/interop/traci/fleet_backend.h"
#include "utm/fleet_step.h"

namespace utm::tools {

/// How to fly the corridor (the options of `utm sweep`, for one run).
struct CorridorFlightOptions {
  policy::AvoidanceMode mode = policy::AvoidanceMode::kHero;
  std::string hero_policy = "policy/hero_corridor.ckpt";  ///< kHero only
  policy::InterceptorMode interceptors = policy::InterceptorMode::kPolicy;
  std::string adversary_policy = "policy/adversary_phase2.ckpt";  ///< kPolicy only
  /// Fleet seed; default the corridor's `seed`. The fleet is scenario::buildCorridorFleet(file,
  /// seed) and the run seed deriveSeed(seed, 0), so with the file's seed the run is the first
  /// seed of `utm sweep` at the file's own demand.
  std::optional<std::uint64_t> seed;
};

/// The generated fleet and what flies it.
struct LoadedCorridor {
  Fleet fleet;
  std::unique_ptr<policy::Actor> hero;       ///< set for AvoidanceMode::kHero
  std::unique_ptr<policy::Actor> adversary;  ///< set for InterceptorMode::kPolicy
  std::uint64_t run_seed = 0;                ///< FleetSim seed
};

/// True when `path` is a corridor scenario file (scenario::decideFileKindOfFile); false for
/// other kinds and for files whose kind cannot be decided (their loader reports the problem).
bool isCorridorFile(const std::string& path);

/// Loads, validates and builds corridor `path` and the policies `options` need. On failure
/// prints the error to stderr (`file:line:col: error: ...` for scenario errors, `path: error:
/// ...` for checkpoints) and returns nullopt; the caller then exits with kExitBadInput.
std::optional<LoadedCorridor> loadCorridorForFlight(const std::string& path,
                                                    const CorridorFlightOptions& options);

/// The TraCI backend flying `loaded` as `options` say (the fleet and the policies are
/// copied). Throws std::invalid_argument as traci::FleetBackend does.
std::unique_ptr<traci::FleetBackend> makeFleetBackend(const LoadedCorridor& loaded,
                                                      const CorridorFlightOptions& options);

}  // namespace utm::tools
