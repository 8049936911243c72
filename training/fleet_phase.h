// The fleet phase (`utm train --phase fleet`, docs/fleet-policy.md): a dense-traffic Hero on the
// multi-intruder observation and a set network, trained among copies of itself in corridor
// fleets with shared-parameter multi-agent PPO (training/fleet_ppo.h), warm-started by behaviour
// cloning of MVP on the six moves.
//
// The pool: `pool` fleets, fleet j from corridor j mod (files + generated) (the stock files
// first, then generated shapes, scenarios/corridor_generator.h, seeds generated_seed_base + ..),
// with density densities[(j / shapes) mod |densities|] flights, built with seed
// pool_seed_base + j — clear of the seeds `utm sweep` evaluates (the file's seed + 0..9) and of
// the generator seeds a held-out evaluation should use (documented in docs/fleet-policy.md).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "training/fleet_ppo.h"

namespace utm::training {

struct FleetPhasePlan {
  /// Corridor files in the pool.
  std::vector<std::string> corridors = {"scenarios/corridors/corridor_high.pbtxt",
                                        "scenarios/corridors/corridor_tube.pbtxt"};
  int generated = 6;                                 ///< generated corridor shapes, >= 0
  std::uint64_t generated_seed_base = 5000;          ///< generator seeds of the training shapes
  std::vector<int> densities = {60, 150, 300, 450};  ///< flights per pool fleet, each >= 1
  int pool = 32;                                     ///< fleets in the pool, >= 1
  std::uint64_t pool_seed_base = 1000;               ///< fleet seeds pool_seed_base + j
  policy::AvoidanceMode teacher = policy::AvoidanceMode::kMvpMoves;  ///< cloning teacher
  int clone_episodes = 8;                          ///< teacher fleet runs (0: no cloning)
  std::uint64_t updates = 70;                      ///< PPO updates after cloning, >= 0
  std::string output = "policy/hero_fleet.ckpt";   ///< checkpoint written at the end
  std::string log_csv = "policy/train_fleet.csv";  ///< one line per update
  int checkpoint_every = 10;  ///< also write `output` every n updates (0: only at the end)
  FleetPpoConfig ppo;         ///< PPO settings (seed: the run's seed)
};

struct FleetPhaseProgress {
  std::string stage;       ///< "pool", "clone" or "ppo"
  std::uint64_t done = 0;  ///< finished units of the stage
  std::uint64_t total = 0;
  std::string detail;  ///< one line of figures
};

struct FleetPhaseResult {
  int pool_fleets = 0;
  int clone_samples = 0;
  double clone_accuracy = 0;
  std::uint64_t updates = 0;
  double last_goal_rate = 0;   ///< learners that landed / learners, last update's episodes
  double last_crash_rate = 0;  ///< learners that crashed / learners
  double seconds = 0;
};

/// Builds the pool, clones the teacher, runs the PPO updates, writes plan.output (checkpoint
/// with provenance: command line, seed, commit, phase "fleet", one line per stage in `rounds`)
/// and plan.log_csv. Throws std::invalid_argument for a bad plan, scenario::ScenarioError for a
/// bad corridor file, std::runtime_error for I/O errors.
FleetPhaseResult trainFleetPhase(
    const FleetPhasePlan& plan, std::uint64_t seed, const std::string& command_line,
    const std::string& git_commit,
    const std::function<void(const FleetPhaseProgress&)>& progress = {});

/// The pool of the plan (exposed for tests): fleets in pool order.
std::vector<Fleet> buildFleetPool(const FleetPhasePlan& plan);

}  // namespace utm::training
