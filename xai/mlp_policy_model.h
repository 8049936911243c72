// Adapter: the production policy network (policy::Mlp<float> behind a policy::Normalizer) as an
// xai::PolicyModel, plus the parameter-randomisation hook for the sanity check.
//
// Observations are RAW (as recorded by the simulator); gradients are taken through the
// normaliser (chain rule; 0 for a feature clipped by the normaliser), so attributions are with
// respect to the raw features. Not thread-safe (mutable scratch buffers): use one instance per
// thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"
#include "xai/feature_info.h"
#include "xai/policy_model.h"

namespace utm::xai {

class MlpPolicyModel : public PolicyModel {
 public:
  /// `normalizer.dim()` must equal `net.inputDim()` and the net must have >= 1 layer and >= 2
  /// outputs (std::invalid_argument otherwise). Both are copied.
  MlpPolicyModel(policy::Mlp<float> net, policy::Normalizer normalizer);
  /// The policy network and normaliser of a checkpoint.
  explicit MlpPolicyModel(const policy::Checkpoint& checkpoint);

  int obsDim() const override { return net_.inputDim(); }
  int numActions() const override { return net_.outputDim(); }
  void logits(std::span<const float> obs, std::span<float> out) const override;
  void logitGradient(std::span<const float> obs, int action, std::span<float> grad) const override;
  /// One backward pass with output weights e_a - softmax(logits).
  void logProbGradient(std::span<const float> obs, int action,
                       std::span<float> grad) const override;
  /// sqrt(var_j + eps) of the normaliser (the training std of each raw feature).
  std::vector<double> inputScale() const override;

  const policy::Mlp<float>& network() const { return net_; }
  const policy::Normalizer& normalizer() const { return normalizer_; }

 private:
  void gradientWithWeights(std::span<const float> obs, std::span<const float> out_weights,
                           std::span<float> grad) const;

  policy::Mlp<float> net_;
  policy::Normalizer normalizer_;
  mutable policy::Mlp<float>::Workspace ws_;
  mutable std::vector<float> norm_;
  mutable std::vector<float> gnorm_;
};

/// Feature names and groups of a checkpoint's schema (generic names when it has none).
std::vector<FeatureInfo> checkpointFeatures(const policy::Checkpoint& checkpoint);

/// A randomised copy of a trained network with its label.
struct RandomisedMlp {
  std::string name;  ///< "cascade:L" (layers L.. numLayers()-1 re-initialised) or "full:K"
  MlpPolicyModel model;
  bool full = true;  ///< every layer re-initialised
};

/// Cascading randomisation (Adebayo et al. 2018): stage s = 1..numLayers() re-initialises the
/// top s layers (output layer first) with fresh orthogonal weights (gains hidden_gain for
/// hidden layers and output_gain for the output layer, zero biases, seeded with `seed`), keeping
/// the lower layers and the normaliser. The last stage ("cascade:0") is the fully randomised
/// network. Stages are returned top-down.
std::vector<RandomisedMlp> cascadingRandomisation(const MlpPolicyModel& trained, std::uint64_t seed,
                                                  double hidden_gain = 1.4142135623730951,
                                                  double output_gain = 1.0);

/// `count` >= 0 fully re-initialised copies ("full:1".."full:count"), each with fresh orthogonal
/// weights as above from its own seed derived from `seed`, keeping the normaliser.
std::vector<RandomisedMlp> fullRandomisations(const MlpPolicyModel& trained, std::uint64_t seed,
                                              int count, double hidden_gain = 1.4142135623730951,
                                              double output_gain = 1.0);

}  // namespace utm::xai
