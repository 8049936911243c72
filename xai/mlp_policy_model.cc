#include "xai/mlp_policy_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace utm::xai {

MlpPolicyModel::MlpPolicyModel(policy::Mlp<float> net, policy::Normalizer normalizer)
    : net_(std::move(net)), normalizer_(std::move(normalizer)) {
  if (net_.numLayers() < 1) throw std::invalid_argument("MlpPolicyModel: empty network");
  if (net_.outputDim() < 2) {
    throw std::invalid_argument("MlpPolicyModel: network has " + std::to_string(net_.outputDim()) +
                                " outputs, need >= 2");
  }
  if (normalizer_.dim() != net_.inputDim()) {
    throw std::invalid_argument("MlpPolicyModel: normaliser dim " +
                                std::to_string(normalizer_.dim()) + " != network input " +
                                std::to_string(net_.inputDim()));
  }
  norm_.resize(net_.inputDim());
  gnorm_.resize(net_.inputDim());
}

MlpPolicyModel::MlpPolicyModel(const policy::Checkpoint& checkpoint)
    : MlpPolicyModel(checkpoint.policy, checkpoint.normalizer) {}

std::vector<double> MlpPolicyModel::inputScale() const {
  std::vector<double> s = normalizer_.variance();
  for (double& v : s) v = std::sqrt(v + normalizer_.eps());
  return s;
}

void MlpPolicyModel::logits(std::span<const float> obs, std::span<float> out) const {
  normalizer_.normalize(obs, norm_);
  net_.forward(norm_, out, ws_);
}

void MlpPolicyModel::gradientWithWeights(std::span<const float> obs,
                                         std::span<const float> out_weights,
                                         std::span<float> grad) const {
  normalizer_.normalize(obs, norm_);
  net_.inputGradient(norm_, out_weights, gnorm_, ws_);
  normalizer_.chainGradient(obs, gnorm_, grad);
}

void MlpPolicyModel::logitGradient(std::span<const float> obs, int action,
                                   std::span<float> grad) const {
  std::vector<float> w(numActions(), 0.0f);
  w[action] = 1.0f;
  gradientWithWeights(obs, w, grad);
}

void MlpPolicyModel::logProbGradient(std::span<const float> obs, int action,
                                     std::span<float> grad) const {
  const std::vector<float> w = logProbWeights(*this, obs, action);
  gradientWithWeights(obs, w, grad);
}

std::vector<FeatureInfo> checkpointFeatures(const policy::Checkpoint& checkpoint) {
  if (checkpoint.features.empty()) return genericFeatures(checkpoint.obsDim());
  std::vector<FeatureInfo> out;
  for (const auto& f : checkpoint.features) out.push_back({f.name, f.group});
  return out;
}

std::vector<RandomisedMlp> cascadingRandomisation(const MlpPolicyModel& trained, std::uint64_t seed,
                                                  double hidden_gain, double output_gain) {
  const policy::Mlp<float>& net = trained.network();
  const policy::Mlp<float> fresh =
      policy::Mlp<float>::orthogonal(net.sizes(), hidden_gain, output_gain, seed);
  std::vector<RandomisedMlp> out;
  policy::Mlp<float> current = net;
  for (int l = net.numLayers() - 1; l >= 0; --l) {
    current.weight(l) = fresh.weight(l);
    current.bias(l) = fresh.bias(l);
    out.push_back(
        {"cascade:" + std::to_string(l), MlpPolicyModel(current, trained.normalizer()), l == 0});
  }
  return out;
}

std::vector<RandomisedMlp> fullRandomisations(const MlpPolicyModel& trained, std::uint64_t seed,
                                              int count, double hidden_gain, double output_gain) {
  std::vector<RandomisedMlp> out;
  for (int k = 1; k <= count; ++k) {
    // Odd multiplier of the golden ratio: distinct, decorrelated seeds per copy.
    const std::uint64_t s = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(k);
    out.push_back({"full:" + std::to_string(k),
                   MlpPolicyModel(policy::Mlp<float>::orthogonal(trained.network().sizes(),
                                                                 hidden_gain, output_gain, s),
                                  trained.normalizer()),
                   true});
  }
  return out;
}

}  // namespace utm::xai
