// The five standard PPO probe environments (after Andy Jones' "debugging RL" list), plus a
// time-limit env for the truncation bootstrap. Each isolates one part of the learner:
//   1 ConstantReward     one obs, one step, reward +1            -> V = 1
//   2 ObsReward          obs +-1, one step, reward = obs         -> V(obs) = obs
//   3 TwoStep            obs 0 then 1, reward 1 at the end       -> V(first) = gamma, V(second) = 1
//   4 ActionReward       one obs, reward +1 for action 0, -1 else-> pi(0) -> 1
//   5 ObsActionReward    obs +-1, reward +1 if action == (obs<0) -> pi learns the mapping
//   TimeLimit            constant obs, reward 1 per step, cut after `limit` steps (truncated)
//                        or ended (terminated)               -> V = 1/(1-gamma) vs sum of limit
//                        terms
// Every episode is a pure function of the reset seed.
#pragma once

#include <cstdint>
#include <span>

#include "training/env.h"
#include "utm/rng.h"

namespace utm::training::probes {

class ConstantRewardEnv : public Env {
 public:
  int obsDim() const override { return 1; }
  int numActions() const override { return 2; }
  void reset(std::uint64_t, std::span<float> obs) override { obs[0] = 0.0f; }
  StepResult step(int, std::span<float> obs) override {
    obs[0] = 0.0f;
    return {1.0f, true, false};
  }
};

class ObsRewardEnv : public Env {
 public:
  int obsDim() const override { return 1; }
  int numActions() const override { return 2; }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    utm::Rng rng(seed);
    obs_ = rng.uniform() < 0.5 ? -1.0f : 1.0f;
    obs[0] = obs_;
  }
  StepResult step(int, std::span<float> obs) override {
    obs[0] = 0.0f;
    return {obs_, true, false};
  }

 private:
  float obs_ = 0.0f;
};

class TwoStepEnv : public Env {
 public:
  int obsDim() const override { return 1; }
  int numActions() const override { return 2; }
  void reset(std::uint64_t, std::span<float> obs) override {
    t_ = 0;
    obs[0] = 0.0f;
  }
  StepResult step(int, std::span<float> obs) override {
    ++t_;
    obs[0] = 1.0f;
    if (t_ == 1) return {0.0f, false, false};
    return {1.0f, true, false};
  }

 private:
  int t_ = 0;
};

class ActionRewardEnv : public Env {
 public:
  int obsDim() const override { return 1; }
  int numActions() const override { return 2; }
  void reset(std::uint64_t, std::span<float> obs) override { obs[0] = 0.0f; }
  StepResult step(int action, std::span<float> obs) override {
    obs[0] = 0.0f;
    return {action == 0 ? 1.0f : -1.0f, true, false};
  }
  EpisodeInfo episodeInfo() const override { return {1, {}}; }
};

class ObsActionRewardEnv : public Env {
 public:
  int obsDim() const override { return 1; }
  int numActions() const override { return 2; }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    utm::Rng rng(seed);
    obs_ = rng.uniform() < 0.5 ? -1.0f : 1.0f;
    obs[0] = obs_;
  }
  StepResult step(int action, std::span<float> obs) override {
    const int good = obs_ < 0.0f ? 1 : 0;
    correct_ = action == good;
    obs[0] = 0.0f;
    return {correct_ ? 1.0f : -1.0f, true, false};
  }
  EpisodeInfo episodeInfo() const override { return {correct_ ? 1 : 0, {{"obs", obs_}}}; }

 private:
  float obs_ = 0.0f;
  bool correct_ = false;
};

class TimeLimitEnv : public Env {
 public:
  TimeLimitEnv(int limit, bool truncate) : limit_(limit), truncate_(truncate) {}
  int obsDim() const override { return 1; }
  int numActions() const override { return 2; }
  void reset(std::uint64_t, std::span<float> obs) override {
    t_ = 0;
    obs[0] = 0.5f;
  }
  StepResult step(int, std::span<float> obs) override {
    obs[0] = 0.5f;
    ++t_;
    const bool end = t_ >= limit_;
    return {1.0f, end && !truncate_, end && truncate_};
  }

 private:
  int limit_;
  bool truncate_;
  int t_ = 0;
};

}  // namespace utm::training::probes
