// Resource bounds of scenario files (three-agent and corridor schemas): the largest values and
// counts the loaders accept, so that every accepted file is built and simulated in bounded time,
// memory and output. A value beyond a bound is a located error at its field
// (docs/scenario-errors.md, "Resource bounds"). Every bound is far above what the stock,
// regression and generated scenarios use.
#pragma once

#include <cstdint>

namespace utm::scenario {

/// Largest magnitude of any number in a scenario file (coordinates [m], lengths [m], durations
/// [s], rates, weights): 1e6.
inline constexpr double kMaxMagnitude = 1e6;

/// Control step simulation.dt_s [s]: in [0.01, 10] (FCD times are written with 2 decimals).
inline constexpr double kMinDt = 0.01;
inline constexpr double kMaxDt = 10.0;

/// Distance of one action simulation.move_delta_m [m]: >= 1e-3.
inline constexpr double kMinMoveDelta = 1e-3;

/// Clearance-map voxel edge planning.octree_resolution_m [m]: in [0.01, 10].
inline constexpr double kMinResolution = 0.01;
inline constexpr double kMaxResolution = 10.0;

/// Route planner budget planning.max_evaluations: <= 1,000,000 (50 x the default).
inline constexpr int kMaxEvaluations = 1'000'000;

/// Episode step limit (three-agent simulation.max_steps, and a corridor run's steps from its
/// departures and tail): <= 1,000,000 (a day at dt = 0.1 s).
inline constexpr int kMaxSteps = 1'000'000;

/// Three-agent files: agents x max_steps <= 1,000,000 drone-steps per episode (one FCD line
/// each, ~150 bytes: about 150 MB of FCD per episode).
inline constexpr double kMaxAgentSteps = 1e6;

/// Corridor runs: drones x steps <= 1e9 drone-steps (the work of one run).
inline constexpr double kMaxFleetSteps = 1e9;

/// Tube corridors: flights x (centreline points + 3)^2 / 2 <= 2e7, the most straight-segment
/// tests the per-flight route shortcut along the centreline may make (each checks the tube and
/// every obstacle). About 5 s of building at the worst, 200 points and 1,000 flights.
inline constexpr double kMaxTubeRouteTests = 2e7;

/// Route planning of one file (every plan and route check of a three-agent world or a corridor
/// build together): at most 2e8 obstacle checks (utm::RouteRequest::max_obstacle_checks), 3-20 ns
/// each (a sampled state against one box, or a shortcut segment's bounding-box test; a file of
/// 10,000 buildings across a 2 km airspace hits the bound in 0.9 s). Many obstacles, a large
/// airspace with a small clearance margin, and many routes that need the sampling planner are
/// what consume it; the stock and regression files use at most 1.3e6 (corridor_high).
inline constexpr std::int64_t kMaxRouteObstacleChecks = 200'000'000;

/// Largest counts of repeated entries.
inline constexpr int kMaxAgents = 1000;           ///< three-agent `agent`
inline constexpr int kMaxObstacles = 10'000;      ///< `obstacle` (both schemas)
inline constexpr int kMaxVertiports = 1000;       ///< corridor `vertiport`
inline constexpr int kMaxFlights = 100'000;       ///< corridor flights (demand)
inline constexpr int kMaxAltitudeLayers = 100;    ///< corridor `altitude_layers`
inline constexpr int kMaxCentrelinePoints = 200;  ///< corridor `tube.centreline`
inline constexpr int kMaxAdversaryPasses = 1000;  ///< adversary.max_passes
inline constexpr int kMaxEncounterModes = 16;     ///< encounters.adversary_mode

}  // namespace utm::scenario
