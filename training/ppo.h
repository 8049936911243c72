// Proximal Policy Optimization (Schulman et al. 2017) for discrete actions, CleanRL-style: one
// config struct, and the whole collect -> GAE -> minibatch-epochs loop readable in ppo.cc.
//
// Separate policy and value MLPs (paper: obs -> 256 -> 128 -> {6 logits, 1 value}, tanh,
// orthogonal init with gains sqrt(2) / 0.01 / 1). Collection gathers whole episodes
// (episodes_per_update of them, the paper's "batched PPO updates every 10 episodes"), then
// computes GAE(lambda) advantages with value bootstrapping at time-limit truncation and runs
// update_epochs passes of shuffled minibatches with the clipped surrogate loss.
//
// Determinism: episode k is reset with seed deriveSeed(seed, k) and samples its actions from
// its own stream deriveSeed(seed ^ kActionStream, k); the observation normaliser is frozen
// during a collection and updated afterwards in episode order; minibatch shuffling uses the
// trainer's std::mt19937_64. Hence the same config and seed give bit-identical weights, for any
// number of env instances and threads.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "policy/actor.h"
#include "policy/checkpoint.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"
#include "training/adam.h"
#include "training/env.h"

namespace utm::training {

/// Every PPO hyperparameter. Defaults: the paper's values where it gives them (clip 0.2,
/// gamma 0.99, entropy 0.05, grad norm 0.5, Adam lr 3e-4, update every 10 episodes), CleanRL's
/// standard values elsewhere.
struct PpoConfig {
  // --- paper ---
  double clip_eps = 0.2;         ///< surrogate ratio clip epsilon, in (0, 1)
  double gamma = 0.99;           ///< discount factor, in [0, 1]
  double entropy_coef = 0.05;    ///< entropy bonus coefficient, >= 0
  double max_grad_norm = 0.5;    ///< global L2 gradient-norm clip, > 0 (0 disables)
  double learning_rate = 3e-4;   ///< Adam step size, > 0 (phase 3 fine-tuning: 1e-4)
  int episodes_per_update = 10;  ///< whole episodes collected per PPO update, >= 1
  // --- standard PPO details ---
  double gae_lambda = 0.95;              ///< GAE lambda, in [0, 1]
  bool normalize_advantages = true;      ///< per-minibatch advantage standardisation
  int update_epochs = 4;                 ///< passes over the collected batch, >= 1
  int minibatch_size = 256;              ///< target samples per minibatch, >= 1 (the batch is
                                         ///< split into max(1, N / minibatch_size) equal parts)
  double value_coef = 0.5;               ///< value loss weight, >= 0
  bool clip_value_loss = false;          ///< PPO2-style clipped value loss
  double value_clip_eps = 0.2;           ///< value clip range (env reward units), > 0
  bool clip_grad_per_network = true;     ///< clip policy and value gradients separately (the
                                         ///< nets share no weights; a joint clip lets large value
                                         ///< gradients starve the policy); false = one joint norm
  double target_kl = 0.0;                ///< stop the epochs early once approx KL exceeds this
                                         ///< (0 disables)
  double reward_scale = 1.0;             ///< rewards are multiplied by this before GAE, > 0
  bool normalize_observations = true;    ///< running mean/var observation normaliser
  double obs_clip = 10.0;                ///< normalised observation clip, > 0
  int max_episode_steps = 0;             ///< trainer-side truncation (0: the env decides)
  std::vector<int> hidden = {256, 128};  ///< hidden layer widths, each >= 1
  double adam_eps = 1e-5;                ///< Adam epsilon, > 0
  int num_threads = 1;                   ///< collection threads (<= number of envs), >= 1
  int update_threads = 1;  ///< 1: sequential update; 2: the policy and value passes run on two
                           ///< threads (identical results; faster only when both cores are
                           ///< idle — thread hand-offs per minibatch stall on a busy machine)
  std::uint64_t seed = 1;  ///< everything random derives from this

  /// Throws std::invalid_argument naming the first out-of-range field.
  void validate() const;
};

/// One finished training episode, reported to the episode callback in episode order.
struct EpisodeStats {
  std::uint64_t episode = 0;  ///< 0-based index over the trainer's lifetime
  int env_index = 0;          ///< which env instance ran it
  double episode_return = 0;  ///< undiscounted sum of env rewards (before reward_scale)
  int length = 0;             ///< steps
  bool terminated = false;
  bool truncated = false;
  EpisodeInfo info;  ///< from Env::episodeInfo()
};

/// Diagnostics of one PPO update (means over all minibatches run).
struct UpdateStats {
  std::uint64_t update = 0;  ///< 0-based update index
  int samples = 0;           ///< transitions in the batch
  int minibatches = 0;       ///< minibatch gradient steps taken
  double policy_loss = 0;
  double value_loss = 0;
  double entropy = 0;             ///< nats
  double approx_kl = 0;           ///< mean (r - 1) - log r
  double clip_fraction = 0;       ///< fraction of samples with |r - 1| > clip_eps
  double explained_variance = 0;  ///< 1 - Var(returns - V) / Var(returns), before the update
  double policy_grad_norm = 0;    ///< before clipping
  double value_grad_norm = 0;     ///< before clipping
  double seconds = 0;             ///< wall time of the update (no env steps)
};

/// Coefficients of the PPO loss (a view of PpoConfig).
struct PpoLossCoefs {
  double clip_eps = 0.2;
  double value_coef = 0.5;
  double entropy_coef = 0.05;
  bool clip_value_loss = false;
  double value_clip_eps = 0.2;
};

/// Value of the loss and its parts for one minibatch.
struct PpoLossTerms {
  double total = 0;        ///< policy_loss + value_coef * value_loss - entropy_coef * entropy
  double policy_loss = 0;  ///< -mean min(r A, clip(r) A)
  double value_loss = 0;   ///< 0.5 mean (V - R)^2 (or its clipped form)
  double entropy = 0;      ///< mean entropy
  double approx_kl = 0;
  double clip_fraction = 0;
};

/// The PPO minibatch loss and its gradients w.r.t. the network outputs (templated so it can be
/// checked in double precision). logits: A x B, values: 1 x B; per-sample arrays of length B:
/// actions, old_log_probs, advantages (already normalised if wanted), returns, old_values.
/// If grad_logits / grad_values are non-null they receive dLoss/dlogits (A x B) and
/// dLoss/dvalues (1 x B).
template <typename Scalar>
PpoLossTerms ppoLoss(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& logits,
                     const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& values,
                     std::span<const int> actions, std::span<const Scalar> old_log_probs,
                     std::span<const Scalar> advantages, std::span<const Scalar> returns,
                     std::span<const Scalar> old_values, const PpoLossCoefs& coefs,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* grad_logits,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* grad_values);

/// The PPO trainer. Envs are borrowed (not owned) and must outlive the trainer; all must have
/// the same obsDim()/numActions().
class PpoTrainer {
 public:
  using EpisodeCallback = std::function<void(const EpisodeStats&)>;
  using UpdateCallback = std::function<void(const UpdateStats&)>;

  /// Fresh orthogonally initialised networks (seeded from config.seed). Throws
  /// std::invalid_argument for an invalid config or inconsistent envs.
  PpoTrainer(std::vector<Env*> envs, PpoConfig config);
  PpoTrainer(const PpoTrainer&) = delete;
  PpoTrainer& operator=(const PpoTrainer&) = delete;

  /// Collects `episodes` more episodes, running a PPO update after every
  /// episodes_per_update of them (and once more for a final partial batch). Callbacks run on
  /// the calling thread, in episode / update order.
  void train(std::uint64_t episodes, const EpisodeCallback& on_episode = {},
             const UpdateCallback& on_update = {});

  // --- networks, for checkpointing, evaluation and fine-tuning ---
  const policy::Mlp<float>& policyNet() const { return policy_; }
  const policy::Mlp<float>& valueNet() const { return value_; }
  const policy::Normalizer& normalizer() const { return normalizer_; }
  /// Replaces networks and normaliser (e.g. fine-tuning from a checkpoint); shapes must match
  /// the envs. Resets the Adam moments.
  void setNetworks(policy::Mlp<float> policy_net, policy::Mlp<float> value_net,
                   policy::Normalizer normalizer);
  /// Adam moments, RNG and counters for an exact resume.
  policy::ResumeState resumeState() const;
  /// Restores what resumeState() returned (after setNetworks()); throws std::invalid_argument
  /// on size mismatch or an unreadable RNG state.
  void restoreResumeState(const policy::ResumeState& state, std::uint64_t episodes_done);
  /// Fills policy/value/normaliser/resume state and provenance.episodes_trained of `ckpt`.
  void exportTo(policy::Checkpoint& ckpt) const;
  /// setNetworks() from a checkpoint, plus its resume state (if `resume` and present).
  void importFrom(const policy::Checkpoint& ckpt, bool resume);

  /// Frozen inference copy of the current policy (normaliser frozen).
  policy::Actor actor() const;
  /// Action for a raw observation with the current policy and normaliser statistics (not
  /// updated): argmax if `greedy`, else sampled with one uniform draw from `rng`. Allocates
  /// scratch per call; use actor() in hot loops.
  int act(std::span<const float> raw_obs, bool greedy, std::mt19937_64& rng) const;

  std::uint64_t episodesDone() const { return episodes_done_; }
  std::uint64_t updatesDone() const { return updates_done_; }
  const PpoConfig& config() const { return config_; }
  /// Changes the learning rate (e.g. between curriculum phases), > 0.
  void setLearningRate(double lr);

 private:
  // One collected episode (capacity reused across updates).
  struct EpisodeBuffer {
    std::vector<float> obs;        // normalised observations, obs_dim x length, column-major
    std::vector<float> raw_obs;    // raw observations (for the normaliser update)
    std::vector<float> final_obs;  // normalised final observation (bootstrap at truncation)
    std::vector<int> actions;
    std::vector<float> log_probs;
    std::vector<float> rewards;  // scaled by reward_scale
    EpisodeStats stats;
  };
  // Per-thread scratch for acting.
  struct Worker {
    policy::Mlp<float>::Workspace ws;
    std::vector<float> raw;
    std::vector<float> norm;
    std::vector<float> logits;
  };
  // The assembled batch of one update (capacity reused).
  struct Batch {
    Eigen::MatrixXf obs;        // obs_dim x N
    Eigen::MatrixXf final_obs;  // obs_dim x episodes
    std::vector<int> actions;
    std::vector<float> log_probs, rewards, values, advantages, returns;
    std::vector<float> final_values;
    std::vector<int> index;  // shuffled sample order
    // minibatch
    Eigen::MatrixXf mb_obs;
    std::vector<int> mb_actions;
    std::vector<float> mb_log_probs, mb_advantages, mb_returns, mb_values;
    Eigen::MatrixXf grad_logits, grad_values;
    std::vector<float> policy_grad, value_grad;
    policy::Mlp<float>::BatchCache policy_cache, value_cache;
  };

  void collect(std::uint64_t first_episode, int count);
  void runEpisode(Worker& worker, Env& env, std::uint64_t episode, EpisodeBuffer& buf) const;
  UpdateStats update(int count);

  std::vector<Env*> envs_;
  PpoConfig config_;
  int obs_dim_ = 0;
  int num_actions_ = 0;
  policy::Mlp<float> policy_;
  policy::Mlp<float> value_;
  policy::Normalizer normalizer_;
  Adam policy_adam_;
  Adam value_adam_;
  std::mt19937_64 rng_;
  std::uint64_t episodes_done_ = 0;
  std::uint64_t updates_done_ = 0;

  std::vector<EpisodeBuffer> episodes_;
  std::vector<Worker> workers_;
  Batch batch_;
};

}  // namespace utm::training
