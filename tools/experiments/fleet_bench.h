// Fleet step benchmark (`utm bench-fleet`, figures in docs/corridors.md): the cost of one full
// fleet step (conflict detection + intruder selection + observations + one batched Hero
// forward pass + one batched Adversary forward pass for the interceptors + kinematics) on
// synthetic fleets at constant density, single-threaded, with the grid detector and with
// brute-force all-pairs detection; and the step with the fleet (set-network) policy, whose
// observations and forward pass run on FleetBenchConfig::threads threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "policy/fleet_controller.h"
#include "utm/fleet_step.h"

namespace utm::experiments {

struct FleetBenchConfig {
  std::vector<int> sizes = {100, 1000, 10000};  ///< fleet sizes [drones], each >= 1
  double density_per_km2 = 1000.0;              ///< drones per km^2, > 0, same for every size
  int steps = 10;                               ///< timed steps per size, >= 1
  int bruteforce_steps = 3;  ///< timed brute-force steps at >= 10,000 drones, >= 1
  std::string policy =
      "policy/paper/hero_scenario2.ckpt";  ///< Hero checkpoint (fresh net if missing)
  /// Adversary checkpoint for the interceptors (fresh net if missing).
  std::string adversary_policy = "policy/adversary_phase2.ckpt";
  double interceptor_share = 0.05;  ///< share of the drones that are interceptors, [0, 1)
  /// Fleet (set-network) policy, timed as a third mode (fresh K = 8 net if missing).
  std::string fleet_policy = "policy/hero_fleet.ckpt";
  /// Threads of the fleet-policy step (FleetController::setThreads), >= 1; the Hero and
  /// brute-force rows stay single-threaded.
  int threads = 2;
};

/// `n` drones over a square whose side keeps `density_per_km2` drones per km^2:
/// round(interceptor_share x n) interceptors (Role::kAdversary), each spawned 30 m abeam of the
/// cooperative drone it chases (out of the 4 m pass radius for the whole benchmark), the rest
/// cooperative drones in formation pairs (slot 2k+1 flies 3 m left of slot 2k) cruising on
/// straight routes at 20, 30 or 40 m. Same arguments -> same fleet.
/// Ranges: n >= 1, density_per_km2 > 0, interceptor_share in [0, 1).
Fleet syntheticFleet(int n, double density_per_km2, double interceptor_share, std::uint64_t seed);

/// Mean wall time of one fleet step and its parts [ms], and mean detector load per step.
struct FleetStepTiming {
  double step_ms = 0;    ///< decide + advance
  double decide_ms = 0;  ///< FleetController::decide (observations, forward passes)
  /// FleetSim::advance: utm::step (moves, swept collisions, routes, departures, noise), then
  /// conflict detection on the new state and the metrics
  double advance_ms = 0;
  std::size_t candidates = 0;  ///< candidate pairs the detector evaluated
  std::size_t encounters = 0;  ///< pairs with a flag set
};

/// Times `steps` (>= 1) steps of `fleet` after 3 warm-up steps, all cooperative drones on the
/// Hero policy, or on `fleet_policy` (AvoidanceMode::kFleet) when it is given, and interceptors
/// on the Adversary policy; `threads` (>= 1) as FleetController::setThreads.
FleetStepTiming timeFleetSteps(const Fleet& fleet, const policy::Actor& hero,
                               const policy::Actor& adversary, DetectionMode mode, int steps,
                               const policy::FleetActor* fleet_policy = nullptr, int threads = 1);

/// One fleet size.
struct FleetBenchRow {
  int drones = 0;
  int interceptors = 0;
  FleetStepTiming grid;   ///< grid detector
  FleetStepTiming brute;  ///< brute-force detector
  FleetStepTiming fleet;  ///< grid detector, cooperative drones on the fleet policy
};

struct FleetBenchResult {
  std::string policy_source;        ///< checkpoint path, or "fresh orthogonal init (...)"
  std::string adversary_source;     ///< likewise for the Adversary
  std::string fleet_source;         ///< likewise for the fleet policy
  std::string dense_kernel;         ///< policy::denseKernelName of the kernel in use
  std::vector<FleetBenchRow> rows;  ///< in config.sizes order
};

/// Runs the benchmark (synthetic fleets with seed 42). `on_row` is called after each size with
/// the result so far (its last row is the new one). Throws std::invalid_argument for an
/// interceptor share outside [0, 1).
FleetBenchResult runFleetBench(const FleetBenchConfig& config,
                               const std::function<void(const FleetBenchResult&)>& on_row = {});

}  // namespace utm::experiments
