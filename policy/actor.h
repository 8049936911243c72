// Inference wrapper for a trained policy: raw observation -> normaliser -> policy MLP ->
// greedy or sampled action. This is what `utm run` and the benchmarks call per decision.
// An Actor owns scratch buffers: use one Actor per thread.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "policy/dense_kernel.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"

namespace utm {
class Rng;
}

namespace utm::policy {

class Actor {
 public:
  /// `normalizer.dim()` must equal `policy.inputDim()` (throws std::invalid_argument).
  Actor(Mlp<float> policy, Normalizer normalizer);

  int obsDim() const { return policy_.inputDim(); }
  int numActions() const { return policy_.outputDim(); }
  const Mlp<float>& policy() const { return policy_; }
  const Normalizer& normalizer() const { return normalizer_; }

  /// Logits for a raw observation (size obsDim()); the span is valid until the next call.
  std::span<const float> logits(std::span<const float> raw_obs);
  /// argmax of the logits (single decision: normalise + batch-1 forward + argmax).
  int greedy(std::span<const float> raw_obs);
  /// Action sampled from softmax(logits) with one rng.uniform() draw.
  int sample(std::span<const float> raw_obs, utm::Rng& rng);
  /// Action probabilities (size numActions()).
  void probabilities(std::span<const float> raw_obs, std::span<float> probs);

  /// Greedy actions for many observations at once (one batched forward through denseAffine
  /// with `kernel`, which must be available; its logits agree with logits() to float
  /// rounding): raw_obs is obsDim() x N (column per drone, N >= 0), actions.size() == N.
  void greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs, std::span<int> actions,
                   DenseKernel kernel = bestDenseKernel());

 private:
  Mlp<float> policy_;
  Normalizer normalizer_;
  Mlp<float>::Workspace ws_;
  std::array<Eigen::MatrixXf, 2> layers_;  ///< greedyBatch layer outputs (ping-pong)
  Eigen::MatrixXf batch_;
  std::vector<float> obs_;
  std::vector<float> logits_;
};

}  // namespace utm::policy
