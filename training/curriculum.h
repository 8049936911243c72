// The paper's three-phase curriculum: Phase 1 (Hero goal seeking), Phase 2 (Adversary vs the
// frozen Phase 1 Hero), Phase 3 Scenario 1 and Scenario 2 (Hero fine-tuned from Phase 1 against
// the frozen Phase 2 Adversary). Each phase trains PPO on its stock scenario file, logs the
// Fig. 1 series per episode to a CSV, checkpoints periodically for resuming and writes the
// final checkpoint with its provenance. After the paper's four phases, the corridor phase
// (training/corridor_env.h) fine-tunes the Scenario 2 Hero in generated corridor traffic.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "training/ppo.h"
#include "training/rewards.h"
#include "utm/observation_layout.h"

namespace utm::training {

/// One phase of the curriculum.
struct PhaseSpec {
  Phase phase = Phase::kPhase1;
  std::string scenario_file;         ///< stock scenario the environment is built from
  std::uint64_t episodes = 1000;     ///< paper: 1000 (phases 1, 2), 7000 (s1, s2)
  double learning_rate = 3e-4;       ///< paper: 3e-4 (phases 1, 2), 1e-4 (s1, s2)
  std::string output;                ///< final checkpoint path
  std::string init_checkpoint;       ///< s1, s2: Phase 1 Hero to fine-tune from
  std::string hero_checkpoint;       ///< phase 2: frozen Hero (and Friend) policy
  std::string adversary_checkpoint;  ///< s1, s2: frozen Adversary policy
  std::string log_csv;               ///< training log (one row per episode)
  /// Corridor phase: `scenario_file` is a corridor file; the fleet pool holds one generated
  /// fleet per (flight count, seed): flights from `pool_flights`, corridor seed + 1000 + k for
  /// k < pool_seeds (clear of the seeds `utm sweep` evaluates: corridor seed + 0..N-1).
  std::vector<int> pool_flights;
  int pool_seeds = 0;
  /// Observation layout of a network trained from scratch (with init_checkpoint the
  /// checkpoint's own layout is kept).
  ObservationLayout layout = ObservationLayout::kPaper;
  /// s1, s2: adversary population instead of adversary_checkpoint: trained Adversaries (paths)
  /// and scripted pursuers (one per lead time [s]); each episode flies one of them, uniformly.
  std::vector<std::string> adversary_population;
  std::vector<double> pursuit_leads;
  /// Fixed encounters mixed into the episodes: each episode flies one of these scenario files
  /// (uniformly) with probability mixed_fraction in [0, 1], else `scenario_file`'s encounter.
  std::vector<std::string> mixed_scenarios;
  double mixed_fraction = 0.0;
  /// s1, s2: the Adversaries of the mixed-in fixed encounters (UtmEnv::
  /// setFixedEncounterPopulation): trained Adversaries (paths) and scripted pursuers (lead times
  /// [s]); both empty = the main population flies them too.
  std::vector<std::string> mixed_population;
  std::vector<double> mixed_pursuit_leads;
  /// Non-zero: the phase's PPO seed is derived once more with this salt, so that phases of one
  /// run with the same phase kind (several fresh Adversaries of one round) differ.
  std::uint64_t seed_salt = 0;
  /// Rewards of the learner (time_observed is set by the environment from the layout).
  RewardConfig rewards;
  /// PPO entropy coefficient of this phase (unset: TrainOptions::ppo's, the paper's 0.05).
  std::optional<double> entropy_coef;
  /// Provenance lines of earlier rounds of a multi-round curriculum (Provenance::rounds).
  std::vector<std::string> rounds;
};

/// PPO settings of every phase: PpoConfig's defaults with reward_scale 0.01 (the phases' rewards
/// reach several hundred per episode; scaled, the value targets stay near 1).
PpoConfig curriculumPpo();

/// Options shared by every phase.
struct TrainOptions {
  std::uint64_t seed = 1;           ///< PPO seed of phase 1; later phases use derived seeds
  int envs = 2;                     ///< environment instances collected in parallel, >= 1
  int threads = 2;                  ///< collection threads, 1..envs
  int checkpoint_every = 10;        ///< updates between resume checkpoints, >= 1
  bool resume = false;              ///< continue from `<output>.resume` when present
  std::string command_line;         ///< recorded in the provenance
  std::string git_commit;           ///< recorded in the provenance
  PpoConfig ppo = curriculumPpo();  ///< base PPO settings (learning rate, seed set per phase)
};

/// Progress of a running phase, reported after every episode.
struct PhaseProgress {
  Phase phase = Phase::kPhase1;
  std::uint64_t episode = 0;  ///< episodes done
  std::uint64_t total = 0;    ///< episodes planned
  double goal_rate = 0;       ///< last 100 episodes
  double collision_rate = 0;  ///< last 100 episodes
  double evasion_rate = 0;    ///< last 100 episodes
  double mean_reward = 0;     ///< last 100 episodes
};

using ProgressFn = std::function<void(const PhaseProgress&)>;

/// Final metrics of a phase (last 100 episodes), also stored in the checkpoint provenance.
struct PhaseResult {
  std::uint64_t episodes = 0;
  double goal_rate = 0;
  double collision_rate = 0;
  double timeout_rate = 0;
  double evasion_rate = 0;
  double mean_reward = 0;
  double seconds = 0;  ///< wall time of this run of the phase
};

/// The stock curriculum: scenario files from `scenario_dir`, checkpoints and logs in
/// `policy_dir`, the paper's episode counts scaled by `episode_scale` (1 = the paper's).
std::vector<PhaseSpec> stockCurriculum(const std::string& scenario_dir,
                                       const std::string& policy_dir, double episode_scale = 1.0);

/// The corridor phase: fine-tunes `policy_dir`/paper/hero_scenario2.ckpt in `corridor_file` traffic
/// (pool of 25, 50 and 100 flights x 4 seeds) for 6,000 x episode_scale episodes at 1e-4, to
/// `policy_dir`/hero_corridor.ckpt with the log train_corridor.csv.
PhaseSpec corridorPhase(const std::string& corridor_file, const std::string& policy_dir,
                        double episode_scale = 1.0);

/// Trains one phase. Throws std::runtime_error on I/O or checkpoint errors.
PhaseResult trainPhase(const PhaseSpec& spec, const TrainOptions& options,
                       const ProgressFn& progress = {});

}  // namespace utm::training
