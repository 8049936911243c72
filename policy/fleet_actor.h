// Inference wrapper for a trained set-network (fleet) policy: raw observations of many drones
// -> normaliser -> IntruderSetNet -> logits or greedy actions, plus the attention weights that
// say which intruder drove each decision. An instance owns its scratch buffers: use one per
// thread (it may run its own worker threads inside a call, see setThreads).
//
// The forward pass is policy::setNetInfer (valid slots only, the AVX2 kernel where available),
// over fixed chunks of kChunk drones. The chunks are the same whatever the thread count, and
// each is computed alone, so the outputs are identical at any thread count.
//
// Observations follow IntruderSetNet's input layout (own features, then max_intruders slots of
// intruder_dim features; one column per drone) with a K x N 0/1 mask of the valid slots. The
// normaliser acts per input row, so the policy stays permutation-invariant only if its
// statistics are the same for every slot (a fleet trainer shares them across slots).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "policy/intruder_set_net.h"
#include "policy/normalizer.h"
#include "policy/set_net_inference.h"

namespace utm::policy {

class FleetActor {
 public:
  /// Drones per chunk of a batched call (the unit of work of one thread).
  static constexpr int kChunk = 256;

  /// `normalizer.dim()` must equal `policy.inputDim()` (and the policy must not be empty);
  /// throws std::invalid_argument otherwise.
  FleetActor(IntruderSetNet<float> policy, Normalizer normalizer);

  int obsDim() const { return policy_.inputDim(); }
  int maxIntruders() const { return policy_.maxIntruders(); }
  int numActions() const { return policy_.outputDim(); }
  const IntruderSetNet<float>& policy() const { return policy_; }
  const Normalizer& normalizer() const { return normalizer_; }

  /// Threads a batched call may use (>= 1, default 1; the calling thread is one of them). Only
  /// batches of more than kChunk drones are split. Throws std::invalid_argument for < 1.
  void setThreads(int threads);
  int threads() const { return threads_; }

  /// Logits of N >= 1 drones: raw_obs is obsDim() x N, mask is maxIntruders() x N; `logits`
  /// becomes numActions() x N. Throws std::invalid_argument on mismatched sizes.
  void logitsBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                   const Eigen::Ref<const Eigen::MatrixXf>& mask, Eigen::MatrixXf& logits);
  /// argmax of the logits per drone (policy::argmax, as Actor); actions.size() == N.
  void greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                   const Eigen::Ref<const Eigen::MatrixXf>& mask, std::span<int> actions);
  /// Attention weights of the last call (maxIntruders() x N; 0 for padded slots, each column
  /// sums to 1 or is all 0 for a drone without intruders).
  Eigen::Ref<const Eigen::MatrixXf> attention() const { return attention_.leftCols(batch_); }

 private:
  /// Per-thread scratch.
  struct Worker {
    Eigen::MatrixXf normalized;  ///< obsDim() x kChunk
    SetNetWorkspace net;
  };

  /// Runs the network on raw_obs / mask into logits_ and attention_ (first N columns).
  void forward(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
               const Eigen::Ref<const Eigen::MatrixXf>& mask);
  /// Drones [start, start + n) of the batch (n <= kChunk), with `worker`'s scratch.
  void forwardChunk(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                    const Eigen::Ref<const Eigen::MatrixXf>& mask, Eigen::Index start,
                    Eigen::Index n, Worker& worker);

  IntruderSetNet<float> policy_;
  Normalizer normalizer_;
  int threads_ = 1;
  std::vector<Worker> workers_;  ///< one per thread
  Eigen::Index batch_ = 0;       ///< drones of the last call
  // Written by the workers at disjoint columns.
  Eigen::MatrixXf logits_;     ///< numActions() x >= N
  Eigen::MatrixXf attention_;  ///< maxIntruders() x >= N
};

}  // namespace utm::policy
