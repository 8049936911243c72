// Inference wrapper for a trained policy: raw observation -> normaliser -> policy MLP ->
// greedy or sampled action. This is what `utm run` and the benchmarks call per decision.
// An Actor owns scratch buffers: use one Actor per thread.
//
// Single decisions (logits, greedy, sample, probabilities) run on the dense kernel chosen at
// construction: kAvx2 goes through a PackedMlp (weights packed once, allocation-free AVX2 + FMA
// matrix-vector products with a fused tanh), kPortable through Mlp::forward (Eigen). The two
// agree to float rounding (~1e-6 relative on the logits), so, as for batched inference,
// machines that pick different kernels can differ in a decision only at a near-tie of logits
// or probabilities; UTM_DENSE_KERNEL=portable reproduces a machine without AVX2.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "policy/dense_kernel.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"
#include "policy/packed_mlp.h"

namespace utm {
class Rng;
}

namespace utm::policy {

class Actor {
 public:
  /// `normalizer.dim()` must equal `policy.inputDim()`, and `kernel` (the single-decision
  /// kernel, see above) must be available; throws std::invalid_argument otherwise.
  Actor(Mlp<float> policy, Normalizer normalizer, DenseKernel kernel = bestDenseKernel());

  int obsDim() const { return policy_.inputDim(); }
  int numActions() const { return policy_.outputDim(); }
  const Mlp<float>& policy() const { return policy_; }
  const Normalizer& normalizer() const { return normalizer_; }
  /// Kernel of the single-decision calls.
  DenseKernel kernel() const { return packed_ ? DenseKernel::kAvx2 : DenseKernel::kPortable; }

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
  std::optional<PackedMlp> packed_;        ///< single-decision network when the kernel is kAvx2
  Mlp<float>::Workspace ws_;               ///< Mlp::forward scratch when it is kPortable
  std::array<Eigen::MatrixXf, 2> layers_;  ///< greedyBatch layer outputs (ping-pong)
  Eigen::MatrixXf batch_;
  std::vector<float> obs_;
  std::vector<float> logits_;
};

}  // namespace utm::policy
