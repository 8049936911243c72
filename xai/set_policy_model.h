// Adapter: the dense-traffic fleet policy (policy::IntruderSetNet<float> behind a
// policy::Normalizer) as an xai::PolicyModel.
//
// Observations are RAW multi-intruder observations (utm/intruder_observation.h: kFleetOwnDim own
// features, then maxIntruders() slots of kFleetIntruderDim features). The slot mask is recovered
// from the features (utm::intruderMaskOf: a slot is real iff its distance feature is > 0) and is
// treated as a constant: the model is differentiated piecewise, with the set of valid slots
// fixed, so every feature of a padded slot gets gradient 0. Gradients are taken through the
// normaliser (chain rule; 0 for a feature clipped by the normaliser), so attributions are with
// respect to the raw features, as for MlpPolicyModel. Not thread-safe (mutable scratch buffers):
// use one instance per thread.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/intruder_set_net.h"
#include "policy/normalizer.h"
#include "xai/policy_model.h"

namespace utm::xai {

class SetPolicyModel final : public PolicyModel {
 public:
  /// The net must have the fleet observation layout (own_dim == utm::kFleetOwnDim,
  /// intruder_dim == utm::kFleetIntruderDim) and >= 2 outputs, and `normalizer.dim()` must equal
  /// `net.inputDim()` (std::invalid_argument otherwise). Both are copied.
  SetPolicyModel(policy::IntruderSetNet<float> net, policy::Normalizer normalizer);
  /// The set-network policy and normaliser of a checkpoint; throws std::invalid_argument unless
  /// checkpoint.isSetNetwork() and it holds a set policy.
  explicit SetPolicyModel(const policy::Checkpoint& checkpoint);

  int obsDim() const override { return net_.inputDim(); }
  int numActions() const override { return net_.outputDim(); }
  /// K, the intruder slots of an observation (>= 1).
  int maxIntruders() const { return net_.maxIntruders(); }

  void logits(std::span<const float> obs, std::span<float> out) const override;
  void logitGradient(std::span<const float> obs, int action, std::span<float> grad) const override;
  /// One backward pass with output weights e_a - softmax(logits).
  void logProbGradient(std::span<const float> obs, int action,
                       std::span<float> grad) const override;
  /// One batched forward pass over the n observations (n >= 0).
  void batchLogits(std::span<const float> obs, int n, std::span<float> out) const override;
  /// sqrt(var_j + eps) of the normaliser (the training std of each raw feature).
  std::vector<double> inputScale() const override;

  /// Attention weights of one raw observation into `weights` (maxIntruders() values): in [0, 1],
  /// 0 for padded slots, summing to 1 over the valid slots (all 0 without intruders).
  void attention(std::span<const float> obs, std::span<float> weights) const;
  /// Gradient of logit `action` with respect to the NORMALISED input z (the network's own input
  /// space, not chained through the normaliser): grad[j] = d logit_a / d z_j, 0 for padded
  /// slots. grad.size() == obsDim(); 0 <= action < numActions().
  void normalizedLogitGradient(std::span<const float> obs, int action, std::span<float> grad) const;

  const policy::IntruderSetNet<float>& network() const { return net_; }
  const policy::Normalizer& normalizer() const { return normalizer_; }

 private:
  /// Normalises `obs` into norm_, its mask into mask_, and runs one forward pass (B = 1).
  const Eigen::MatrixXf& forward(std::span<const float> obs) const;
  /// d (sum_a w_a logit_a) / d z of `obs` into grad (obsDim() values).
  void normalizedGradientWithWeights(std::span<const float> obs, std::span<const float> out_weights,
                                     std::span<float> grad) const;

  policy::IntruderSetNet<float> net_;
  policy::Normalizer normalizer_;
  mutable policy::IntruderSetNet<float>::BatchCache cache_;
  mutable Eigen::MatrixXf norm_;       ///< obsDim() x B normalised inputs
  mutable Eigen::MatrixXf mask_;       ///< maxIntruders() x B slot mask
  mutable Eigen::MatrixXf grad_in_;    ///< obsDim() x 1, d f / d z
  mutable std::vector<float> gparam_;  ///< numParams() parameter-gradient sink of backward()
};

}  // namespace utm::xai
