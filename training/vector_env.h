// A vectorised batch of three-agent environments, EnvPool style: N independent episodes of one
// shared immutable World stepped together, every drone's action supplied by the caller (random,
// scripted or a batched policy; the batch runs no policy itself). One step() writes all Hero
// observations into one contiguous N x kHeroObsDim float matrix plus per-environment reward,
// terminated and truncated arrays, and resets finished environments in the same call.
//
// It lives in training/ (not utm/) because it reports the curriculum rewards of
// training/rewards.h (Phase, RewardConfig, stepReward); the simulation itself is utm::step.
//
// Determinism. Episode e (0, 1, ...) of environment k starts from
// utm::resetState(world, episodeSeed(base_seed, k, e)). Given the same actions, environment k of
// a batch therefore produces exactly (bit for bit) the transitions of one SimState replayed with
// those seeds through utm::step, utm::buildHeroObservation and training::stepReward, whatever N
// is and whatever the other environments do.
//
// Automatic reset (Gymnasium's "same step" mode). When environment k's episode ends in a step,
// that step reports the episode's last reward and terminated/truncated, the observation of the
// final state goes to finalObservations() row k, and observations() row k already holds the
// first observation of episode e + 1. Rows of finalObservations() for environments that did not
// finish are left as they were.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "training/rewards.h"
#include "utm/feature_schema.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::training {

/// Setup of a VectorEnv.
struct VectorEnvConfig {
  int num_envs = 1;                 ///< N, number of environments, >= 1
  std::uint64_t base_seed = 1;      ///< any value; reset seeds derive from it (episodeSeed)
  Phase phase = Phase::kScenario1;  ///< reward phase of the Hero: kPhase1, kScenario1, kScenario2
  RewardConfig rewards;             ///< reward constants (paper defaults)
};

/// Reset seed of episode `episode` (>= 0) of environment `env` (>= 0) in a batch seeded
/// `base_seed`: deriveSeed(deriveSeed(base_seed, env), episode).
std::uint64_t episodeSeed(std::uint64_t base_seed, int env, std::int64_t episode);

class VectorEnv {
 public:
  /// Observation row length: the paper's 36-D Hero observation (utm/feature_schema.h).
  static constexpr int kObsDim = kHeroObsDim;

  /// `world` must contain a Hero; phases kScenario1/kScenario2 also need an Adversary; the phase
  /// must be one where the Hero learns (not kPhase2 or kCorridor). Throws std::invalid_argument
  /// otherwise or when config.num_envs < 1. Starts episode 0 of every environment (reset()).
  VectorEnv(std::shared_ptr<const World> world, VectorEnvConfig config);

  /// N.
  int numEnvs() const { return config_.num_envs; }
  /// Actions per environment and step: one per drone of the World (World::size()).
  int actionsPerEnv() const { return world_->size(); }

  /// Restarts every environment at episode 0 and writes the first observations; rewards,
  /// terminated and truncated become 0.
  void reset();

  /// Advances every environment by one utm::step. `actions` holds numEnvs() x actionsPerEnv()
  /// discrete actions (0..5, utm/actions.h), row k = environment k, column i = drone i of the
  /// World; entries of drones that are not flying are ignored, out-of-range ones fly
  /// forward-level (utm::step). Returns the number of drones that were flying at the start of
  /// the step, summed over the environments (the agent-steps done). Throws
  /// std::invalid_argument, before changing anything, when actions.size() is wrong.
  std::int64_t step(std::span<const int> actions);

  /// N x kObsDim row-major Hero observations after the last reset()/step().
  std::span<const float> observations() const { return obs_; }
  /// Row `env` (0 <= env < numEnvs()) of observations().
  std::span<const float> observation(int env) const;
  /// N x kObsDim: row k is the final observation of environment k's last finished episode.
  std::span<const float> finalObservations() const { return final_obs_; }
  /// N rewards of the last step (training::stepReward of the phase).
  std::span<const float> rewards() const { return rewards_; }
  /// N flags (0/1): the last step ended the episode at the goal or in a collision.
  std::span<const std::uint8_t> terminated() const { return terminated_; }
  /// N flags (0/1): the last step ended the episode at World::sim.max_steps (timeout).
  std::span<const std::uint8_t> truncated() const { return truncated_; }

  /// Index of the episode environment `env` (0 <= env < numEnvs()) is running (0 after
  /// reset()).
  std::int64_t episode(int env) const { return episode_[env]; }
  /// The state of environment `env` (0 <= env < numEnvs()); after an automatic reset the new
  /// episode's start.
  const SimState& state(int env) const { return states_[env]; }
  const World& world() const { return *world_; }

 private:
  void startEpisode(int env);
  void observe(int env, std::span<float> row) const;

  std::shared_ptr<const World> world_;
  VectorEnvConfig config_;
  std::vector<SimState> states_;
  std::vector<std::int64_t> episode_;
  std::vector<float> obs_;
  std::vector<float> final_obs_;
  std::vector<float> rewards_;
  std::vector<std::uint8_t> terminated_;
  std::vector<std::uint8_t> truncated_;
};

}  // namespace utm::training
