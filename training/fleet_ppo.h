// Shared-parameter multi-agent PPO in corridor fleets (`utm train --phase fleet`,
// docs/fleet-policy.md), MAPPO style (Yu et al. 2022): every cooperative drone of a fleet run is
// a learner on ONE policy and ONE value network (permutation-invariant set networks over the
// multi-intruder observation, policy/intruder_set_net.h), so a corridor of 300 cooperative
// drones gives 300 trajectories per episode, all flying among copies of the learning policy.
// Non-cooperative drones fly their routes and interceptors chase in scripted pursuit.
//
// Episode k: fleet pool[derived seed % pool size], the fleet's GPS stream and the action
// sampling seeded from deriveSeed(seed, k); the run is truncated after episode_steps steps (the
// learners still flying bootstrap from the value of their last observation). Rewards:
// training/fleet_rewards.h. Advantages: GAE(lambda) per drone trajectory. Update:
// update_epochs passes (low data reuse) of shuffled minibatches with the clipped surrogate,
// an entropy bonus, per-network gradient-norm clipping, Adam; value normalisation: the value
// network predicts returns standardised with running statistics of the return targets.
//
// Collision guard (FleetPpoConfig::guard): the moves the deployed controller's guard would not
// allow get the logit kMaskedLogit, in sampling and in the loss, so the policy learns the
// distribution it is flown with (Huang & Ontanon 2022, invalid-action masking); the stored
// log-probabilities are those of the masked distribution.
//
// Warm start (clone()): behaviour cloning of a rule-based teacher (e.g. MVP on the six moves)
// flying every cooperative drone, cross-entropy on the teacher's actions; it also fits the
// observation normaliser. PPO then starts from the teacher's behaviour instead of from random
// moves in dense traffic.
//
// Observation normaliser: running statistics per feature, with the K intruder slots sharing
// theirs (pooled), so the normalised input keeps the set network's permutation invariance.
//
// Determinism: episodes run on `threads` workers but are reduced in episode order (the
// observation normaliser is frozen during a collection and merged afterwards in episode order);
// minibatch shuffling uses the trainer's own std::mt19937_64. Same config, pool and seed ->
// bit-identical weights at any thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/fleet_controller.h"
#include "policy/intruder_set_net.h"
#include "policy/normalizer.h"
#include "training/adam.h"
#include "training/fleet_rewards.h"
#include "utm/intruder_observation.h"

namespace utm::training {

/// Logit given to a move the collision guard does not allow (its probability underflows to 0).
inline constexpr float kMaskedLogit = -1e9f;

/// Every hyperparameter of the fleet phase (defaults: CleanRL / MAPPO standard values where they
/// exist, our choice elsewhere).
struct FleetPpoConfig {
  IntruderObservationParams observation;  ///< K, sensing range, zones (zones: from the fleet)
  FleetRewards rewards;
  int embed = 64;                       ///< set-network embedding width, >= 1
  int attention_hidden = 32;            ///< attention scorer width, >= 1
  std::vector<int> trunk = {256, 128};  ///< trunk widths, each >= 1
  double clip_eps = 0.2;                ///< surrogate clip, in (0, 1)
  double gamma = 0.99;                  ///< discount, in [0, 1]
  double gae_lambda = 0.95;             ///< GAE lambda, in [0, 1]
  double entropy_coef = 0.01;           ///< entropy bonus, >= 0
  double value_coef = 0.5;              ///< value loss weight, > 0
  double learning_rate = 3e-4;          ///< Adam step, > 0
  double max_grad_norm = 0.5;           ///< per-network gradient clip, > 0
  double adam_eps = 1e-5;               ///< > 0
  int update_epochs = 2;                ///< passes over a batch, >= 1
  int minibatch_size = 4096;            ///< samples per minibatch (target), >= 1
  int episode_steps = 400;              ///< truncation of a fleet run [steps], >= 1
  int episodes_per_update = 2;          ///< fleet runs per update, >= 1
  int value_warmup_updates = 1;         ///< first updates train the value network only, >= 0
  int threads = 1;                      ///< collection workers, >= 1
  double obs_clip = 10.0;               ///< normalised observation clip, > 0
  int clone_stride = 2;                 ///< clone(): record every n-th step, >= 1
  int clone_epochs = 8;                 ///< clone(): passes over the data, >= 1
  int clone_minibatch = 512;            ///< clone(): samples per minibatch (target), >= 1
  double clone_learning_rate = 1e-3;    ///< clone(): Adam step, > 0
  /// Learners fly through the collision guard (policy/collision_guard.h), as the deployed
  /// fleet controller does: moves it does not allow are masked (logit -> kMaskedLogit) when an
  /// action is sampled and in the update (invalid-action masking).
  bool guard = true;
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the first out-of-range field.
  void validate() const;
};

/// One collected fleet episode (reported in episode order).
struct FleetEpisodeStats {
  std::uint64_t episode = 0;  ///< 0-based index over the trainer's lifetime
  int fleet = 0;              ///< pool index
  int steps = 0;              ///< fleet steps run
  int learners = 0;           ///< cooperative drones that flew
  int samples = 0;            ///< learner decisions
  double mean_reward = 0.0;   ///< per decision
  int goals = 0;              ///< learners that landed at their goal
  int crashes = 0;            ///< learners that crashed
  double los_share = 0.0;     ///< share of decisions taken in LoS
  /// Share of decisions in which the collision guard masked at least one move (0 without it).
  double guarded_share = 0.0;
};

/// One PPO update (means over the minibatches).
struct FleetUpdateStats {
  std::uint64_t update = 0;
  int samples = 0;
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;  ///< of the (normalised) value before the update
  bool value_only = false;        ///< a value warm-up update
  double seconds = 0;             ///< wall time of collection + update
};

/// clone() progress: one pass over the teacher's data.
struct FleetCloneStats {
  int epoch = 0;
  int samples = 0;
  double loss = 0;      ///< mean cross-entropy [nats]
  double accuracy = 0;  ///< share of samples whose argmax is the teacher's action
};

class FleetPpoTrainer {
 public:
  using EpisodeCallback = std::function<void(const FleetEpisodeStats&)>;
  using UpdateCallback = std::function<void(const FleetUpdateStats&)>;
  using CloneCallback = std::function<void(const FleetCloneStats&)>;

  /// `fleets`: non-empty pool, each with at least one cooperative flight, shared read-only.
  /// The observation's zones are taken from config.observation (set them from the fleets'
  /// Fleet::conflict). Fresh orthogonally initialised networks. Throws std::invalid_argument.
  FleetPpoTrainer(std::shared_ptr<const std::vector<Fleet>> fleets, FleetPpoConfig config);

  /// Behaviour cloning of `teacher` (a rule-based mode on the six moves: kMvpMoves or kNone)
  /// over `episodes` fleet runs of episode_steps steps; fits the normaliser first.
  void clone(policy::AvoidanceMode teacher, int episodes, const CloneCallback& on_epoch = {});

  /// Runs `updates` PPO updates (episodes_per_update fleet runs each).
  void train(std::uint64_t updates, const EpisodeCallback& on_episode = {},
             const UpdateCallback& on_update = {});

  const policy::IntruderSetNet<float>& policyNet() const { return policy_; }
  const policy::IntruderSetNet<float>& valueNet() const { return value_; }
  const policy::Normalizer& normalizer() const { return normalizer_; }
  std::uint64_t episodesDone() const { return episodes_done_; }
  std::uint64_t updatesDone() const { return updates_done_; }
  const FleetPpoConfig& config() const { return config_; }
  /// Fills role, networks, normaliser, features (of the pool's first fleet) and
  /// provenance.episodes_trained of `ckpt`.
  void exportTo(policy::Checkpoint& ckpt) const;
  /// Starts from a checkpoint's set networks and normaliser (shapes must match).
  void importFrom(const policy::Checkpoint& ckpt);

 private:
  struct Episode;  // one collected fleet run
  struct Scratch;  // per-worker buffers
  void collect(std::uint64_t episode, Scratch& w, Episode& out) const;
  void update(std::vector<Episode>& episodes, FleetUpdateStats& stats, bool value_only);

  std::shared_ptr<const std::vector<Fleet>> fleets_;
  FleetPpoConfig config_;
  policy::SetNetShape shape_;
  policy::IntruderSetNet<float> policy_;
  policy::IntruderSetNet<float> value_;
  policy::Normalizer normalizer_;
  Adam policy_adam_, value_adam_;
  double ret_count_ = 0, ret_mean_ = 0, ret_m2_ = 0;  // running return statistics
  std::mt19937_64 rng_;
  std::uint64_t episodes_done_ = 0;
  std::uint64_t updates_done_ = 0;
};

}  // namespace utm::training
