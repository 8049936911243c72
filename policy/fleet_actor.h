// Inference wrapper for a trained set-network (fleet) policy: raw observations of many drones
// -> normaliser -> IntruderSetNet -> logits or greedy actions, plus the attention weights that
// say which intruder drove each decision. An instance owns its scratch buffers: use one per
// thread.
//
// Observations follow IntruderSetNet's input layout (own features, then max_intruders slots of
// intruder_dim features; one column per drone) with a K x N 0/1 mask of the valid slots. The
// normaliser acts per input row, so the policy stays permutation-invariant only if its
// statistics are the same for every slot (a fleet trainer shares them across slots).
#pragma once

#include <Eigen/Core>
#include <span>

#include "policy/intruder_set_net.h"
#include "policy/normalizer.h"

namespace utm::policy {

class FleetActor {
 public:
  /// `normalizer.dim()` must equal `policy.inputDim()` (and the policy must not be empty);
  /// throws std::invalid_argument otherwise.
  FleetActor(IntruderSetNet<float> policy, Normalizer normalizer);

  int obsDim() const { return policy_.inputDim(); }
  int maxIntruders() const { return policy_.maxIntruders(); }
  int numActions() const { return policy_.outputDim(); }
  const IntruderSetNet<float>& policy() const { return policy_; }
  const Normalizer& normalizer() const { return normalizer_; }

  /// Logits of N >= 1 drones: raw_obs is obsDim() x N, mask is maxIntruders() x N; `logits`
  /// becomes numActions() x N. Throws std::invalid_argument on mismatched sizes.
  void logitsBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                   const Eigen::Ref<const Eigen::MatrixXf>& mask, Eigen::MatrixXf& logits);
  /// argmax of the logits per drone (policy::argmax, as Actor); actions.size() == N.
  void greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                   const Eigen::Ref<const Eigen::MatrixXf>& mask, std::span<int> actions);
  /// Attention weights of the last call (maxIntruders() x N; 0 for padded slots, each column
  /// sums to 1 or is all 0 for a drone without intruders).
  const Eigen::MatrixXf& attention() const { return policy_.attention(cache_); }

 private:
  const Eigen::MatrixXf& forward(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                                 const Eigen::Ref<const Eigen::MatrixXf>& mask);

  IntruderSetNet<float> policy_;
  Normalizer normalizer_;
  Eigen::MatrixXf normalized_;  ///< obsDim() x N scratch
  IntruderSetNet<float>::BatchCache cache_;
};

}  // namespace utm::policy
