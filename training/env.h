// The environment interface the PPO trainer learns through. The simulator's phases (Hero goal
// seeking, Adversary interception, Phase 3 scenarios) implement it; so do the probe
// environments of the tests.
//
// Contract:
// - reset(seed, obs) starts a new episode fully determined by `seed` and writes the first
//   observation (obs.size() == obsDim()).
// - step(action, obs) applies 0 <= action < numActions(), writes the next observation and
//   returns the reward. When the episode ends it sets `terminated` (a true terminal state:
//   goal, collision, ... — no future reward) or `truncated` (cut by a time limit: the trainer
//   bootstraps with the value of the final observation, which step() must still write).
//   After an end the trainer calls episodeInfo() once, then reset() before stepping again.
// - step() must not throw (report faults through the episode outcome instead).
// - One Env instance is only ever used by one thread at a time; distinct instances may be
//   stepped concurrently by different threads.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>

namespace utm::training {

/// Result of one environment step.
struct StepResult {
  float reward = 0.0f;      ///< reward for this transition (env units)
  bool terminated = false;  ///< episode ended in a terminal state (no bootstrap)
  bool truncated = false;   ///< episode cut by a time limit (bootstrap from the final obs)
};

/// Env-defined summary of the episode that just ended (e.g. outcome goal/collision/timeout,
/// closest approach). Passed through to the trainer's per-episode callback.
struct EpisodeInfo {
  int outcome = 0;                       ///< env-defined code
  std::map<std::string, double> values;  ///< env-defined named metrics
};

class Env {
 public:
  virtual ~Env() = default;
  /// Observation size, >= 1, constant for the instance.
  virtual int obsDim() const = 0;
  /// Number of discrete actions, >= 1, constant for the instance.
  virtual int numActions() const = 0;
  /// Starts an episode determined by `seed`; writes the first observation.
  virtual void reset(std::uint64_t seed, std::span<float> obs) = 0;
  /// Advances one step with `action`; writes the next (or final) observation.
  virtual StepResult step(int action, std::span<float> obs) = 0;
  /// Summary of the episode that just ended; called once after terminated/truncated.
  virtual EpisodeInfo episodeInfo() const { return {}; }
};

}  // namespace utm::training
