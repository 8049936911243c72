// Abstract differentiable policy seen by the explainability methods.
//
// The XAI library never depends on a concrete network: anything that maps one observation to
// action logits and can return the gradient of one logit with respect to the observation can be
// explained. The production MLP implements this through an adapter at integration time.
//
// Conventions: observations are float spans of length obsDim(); action indices are in
// [0, numActions()); the policy is categorical, pi(a|s) = softmax(logits(s))_a.
#pragma once

#include <span>
#include <vector>

namespace utm::xai {

class PolicyModel {
 public:
  virtual ~PolicyModel() = default;

  /// Length of an observation vector (>= 1).
  virtual int obsDim() const = 0;
  /// Number of discrete actions (>= 2).
  virtual int numActions() const = 0;

  /// Action logits of one observation. obs.size() == obsDim(), out.size() == numActions().
  virtual void logits(std::span<const float> obs, std::span<float> out) const = 0;

  /// Gradient of logit `action` with respect to the observation: grad[j] = d logit_a / d obs_j.
  /// grad.size() == obsDim(); 0 <= action < numActions().
  virtual void logitGradient(std::span<const float> obs, int action,
                             std::span<float> grad) const = 0;

  /// Gradient of log pi(action|obs) with respect to the observation. The default computes
  /// d logit_a - sum_b pi_b d logit_b from numActions() logitGradient() calls; a network
  /// adapter should override it with one backward pass.
  virtual void logProbGradient(std::span<const float> obs, int action, std::span<float> grad) const;

  /// Logits of `n` observations stored row-major in `obs` (n * obsDim() floats) into `out`
  /// (n * numActions() floats, row-major). The default loops over logits().
  virtual void batchLogits(std::span<const float> obs, int n, std::span<float> out) const;

  /// Optional capability: the per-feature scale s_j the model divides its input by before the
  /// network sees it (for a standardising normaliser, z_j = (x_j - mean_j) / s_j with s_j the
  /// training std, in feature units). Multiplying d f / d x_j by s_j gives d f / d z_j, the
  /// gradient in the network's own input space. Empty (the default) when the model has none.
  virtual std::vector<double> inputScale() const { return {}; }
};

/// Numerically stable softmax of `logits` into `probs` (same size, >= 1). Probabilities are
/// in [0, 1] and sum to 1.
void softmax(std::span<const float> logits, std::span<double> probs);

/// log softmax of `logits` into `log_probs` (same size, >= 1); values <= 0.
void logSoftmax(std::span<const float> logits, std::span<double> log_probs);

/// pi(.|obs) of `model` (numActions() entries).
std::vector<double> actionProbabilities(const PolicyModel& model, std::span<const float> obs);

/// Output weights e_action - pi(.|obs) of `model`: weighting the logits' gradients by them gives
/// d log pi(action|obs) / d obs (for adapters' logProbGradient overrides).
std::vector<float> logProbWeights(const PolicyModel& model, std::span<const float> obs, int action);

/// Index of the largest entry (first one on ties); values.size() >= 1.
int argmax(std::span<const double> values);

/// Greedy action argmax_a logit_a(obs) of `model` (first index on ties).
int greedyAction(const PolicyModel& model, std::span<const float> obs);

}  // namespace utm::xai
