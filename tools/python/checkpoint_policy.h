// A trained policy for Python callers (utmsim.Policy, docs/python.md): greedy actions of a
// checkpoint from raw observations, one at a time or batched. MLP checkpoints (the Hero and
// Adversary policies) read the observation of their layout (utmsim.Env gives the Hero's);
// set-network checkpoints (policy/hero_fleet.ckpt) read the multi-intruder observation
// (utmsim.FleetEnv), their slot mask derived from the features (utm::intruderMaskOf).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "policy/actor.h"
#include "policy/checkpoint.h"
#include "policy/fleet_actor.h"

namespace utm::python {

class CheckpointPolicy {
 public:
  /// Loads checkpoint `path`; throws as policy::loadCheckpoint, and std::invalid_argument for a
  /// checkpoint with an evasion or predictive shield (both need the simulation state).
  explicit CheckpointPolicy(const std::string& path);

  int obsDim() const { return checkpoint_.obsDim(); }
  int numActions() const { return checkpoint_.actDim(); }
  const policy::Checkpoint& checkpoint() const { return checkpoint_; }

  /// Greedy action of one observation (size obsDim()): for MLP checkpoints policy::Actor::greedy,
  /// the decision `utm run` takes for a policy-flown drone. Throws std::invalid_argument on a
  /// wrong size.
  int act(std::span<const float> obs);
  /// Greedy actions of `n` observations, row-major n x obsDim() (one batched forward pass;
  /// its logits agree with act()'s to float rounding). actions.size() == n.
  void actBatch(std::span<const float> obs, int n, std::span<int> actions);
  /// As actBatch, each row's action restricted to the moves of its `allowed` bits (n entries,
  /// CollisionGuard::allowedMoves, FleetEnv::allowedMoves): the highest logit among them (the
  /// lower index on ties), as the guarded fleet controller. Set-network checkpoints only: throws
  /// std::invalid_argument for MLP checkpoints, a wrong size or an entry without an allowed
  /// move.
  void actBatchAllowed(std::span<const float> obs, int n, std::span<const std::uint8_t> allowed,
                       std::span<int> actions);

 private:
  /// Throws std::invalid_argument unless obs holds n rows of obsDim() and actions n entries.
  void checkSizes(std::span<const float> obs, int n, std::span<const int> actions) const;
  /// mask_ = the slot masks of n set-network observations (intruderMaskOf).
  void fillSlotMasks(std::span<const float> obs, int n);

  policy::Checkpoint checkpoint_;
  std::unique_ptr<policy::Actor> mlp_;
  std::unique_ptr<policy::FleetActor> set_;
  Eigen::MatrixXf mask_;
  Eigen::MatrixXf logits_;
};

}  // namespace utm::python
