#include "training/vector_env.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "utm/observation.h"
#include "utm/step.h"

namespace utm::training {

namespace {

/// Row `env` of an N x kObsDim matrix.
template <typename T>
std::span<T> matrixRow(std::span<T> matrix, int env) {
  return matrix.subspan(static_cast<std::size_t>(env) * VectorEnv::kObsDim, VectorEnv::kObsDim);
}

}  // namespace

std::uint64_t episodeSeed(std::uint64_t base_seed, int env, std::int64_t episode) {
  return deriveSeed(deriveSeed(base_seed, static_cast<std::uint64_t>(env)),
                    static_cast<std::uint64_t>(episode));
}

VectorEnv::VectorEnv(std::shared_ptr<const World> world, VectorEnvConfig config)
    : world_(std::move(world)), config_(config) {
  if (!world_ || world_->hero < 0) {
    throw std::invalid_argument("VectorEnv needs a scenario with a HERO agent");
  }
  if (config_.phase == Phase::kPhase2 || config_.phase == Phase::kCorridor) {
    throw std::invalid_argument(std::string("VectorEnv reports Hero rewards; phase ") +
                                phaseName(config_.phase) + " has another learner");
  }
  if (config_.phase != Phase::kPhase1 && world_->adversary < 0) {
    throw std::invalid_argument(std::string("phase ") + phaseName(config_.phase) +
                                " needs a scenario with an ADVERSARY agent");
  }
  if (config_.num_envs < 1) {
    throw std::invalid_argument("VectorEnv: num_envs must be >= 1, got " +
                                std::to_string(config_.num_envs));
  }
  const auto n = static_cast<std::size_t>(config_.num_envs);
  states_.resize(n);
  episode_.assign(n, 0);
  obs_.assign(n * kObsDim, 0.0f);
  final_obs_.assign(n * kObsDim, 0.0f);
  rewards_.assign(n, 0.0f);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  reset();
}

std::span<const float> VectorEnv::observation(int env) const {
  return matrixRow(std::span<const float>(obs_), env);
}

void VectorEnv::observe(int env, std::span<float> row) const {
  const World& w = *world_;
  buildHeroObservation(w, states_[env], w.hero, w.adversary, w.friend_, row);
}

void VectorEnv::startEpisode(int env) {
  states_[env] = resetState(*world_, episodeSeed(config_.base_seed, env, episode_[env]));
  observe(env, matrixRow(std::span<float>(obs_), env));
}

void VectorEnv::reset() {
  std::fill(episode_.begin(), episode_.end(), 0);
  std::fill(rewards_.begin(), rewards_.end(), 0.0f);
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  for (int k = 0; k < numEnvs(); ++k) startEpisode(k);
}

std::int64_t VectorEnv::step(std::span<const int> actions) {
  const World& w = *world_;
  const auto per_env = static_cast<std::size_t>(actionsPerEnv());
  if (actions.size() != per_env * static_cast<std::size_t>(numEnvs())) {
    throw std::invalid_argument("VectorEnv::step: expected " + std::to_string(per_env * numEnvs()) +
                                " actions, got " + std::to_string(actions.size()));
  }
  std::int64_t agent_steps = 0;
  for (int k = 0; k < numEnvs(); ++k) {
    SimState& s = states_[k];
    for (int i = 0; i < w.size(); ++i) agent_steps += s.flying(i) ? 1 : 0;
    const RewardMemo before = rewardMemo(w, s);
    utm::step(w, s, actions.subspan(k * per_env, per_env));
    rewards_[k] = static_cast<float>(stepReward(config_.phase, config_.rewards, w, before, s));
    terminated_[k] =
        s.outcome == EpisodeStatus::kGoalReached || s.outcome == EpisodeStatus::kCollision;
    truncated_[k] = s.outcome == EpisodeStatus::kTimeout;
    if (s.outcome == EpisodeStatus::kRunning) {
      observe(k, matrixRow(std::span<float>(obs_), k));
      continue;
    }
    observe(k, matrixRow(std::span<float>(final_obs_), k));
    ++episode_[k];
    startEpisode(k);
  }
  return agent_steps;
}

}  // namespace utm::training
