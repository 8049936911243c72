#include "xai/set_policy_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "utm/intruder_observation.h"

namespace utm::xai {
namespace {

const policy::IntruderSetNet<float>& setPolicyOf(const policy::Checkpoint& checkpoint) {
  if (!checkpoint.isSetNetwork() || !checkpoint.set_policy) {
    throw std::invalid_argument("SetPolicyModel: the checkpoint holds no set-network policy");
  }
  return *checkpoint.set_policy;
}

}  // namespace

SetPolicyModel::SetPolicyModel(policy::IntruderSetNet<float> net, policy::Normalizer normalizer)
    : net_(std::move(net)), normalizer_(std::move(normalizer)) {
  const policy::SetNetShape& s = net_.shape();
  if (s.own_dim != kFleetOwnDim || s.intruder_dim != kFleetIntruderDim) {
    throw std::invalid_argument("SetPolicyModel: network own/intruder dims " +
                                std::to_string(s.own_dim) + "/" + std::to_string(s.intruder_dim) +
                                " != the fleet observation's " + std::to_string(kFleetOwnDim) +
                                "/" + std::to_string(kFleetIntruderDim));
  }
  if (net_.outputDim() < 2) {
    throw std::invalid_argument("SetPolicyModel: network has " + std::to_string(net_.outputDim()) +
                                " outputs, need >= 2");
  }
  if (normalizer_.dim() != net_.inputDim()) {
    throw std::invalid_argument("SetPolicyModel: normaliser dim " +
                                std::to_string(normalizer_.dim()) + " != network input " +
                                std::to_string(net_.inputDim()));
  }
  norm_.resize(net_.inputDim(), 1);
  mask_.resize(net_.maxIntruders(), 1);
  gparam_.resize(net_.numParams());
}

SetPolicyModel::SetPolicyModel(const policy::Checkpoint& checkpoint)
    : SetPolicyModel(setPolicyOf(checkpoint), checkpoint.normalizer) {}

std::vector<double> SetPolicyModel::inputScale() const {
  std::vector<double> s = normalizer_.variance();
  for (double& v : s) v = std::sqrt(v + normalizer_.eps());
  return s;
}

const Eigen::MatrixXf& SetPolicyModel::forward(std::span<const float> obs) const {
  const auto d = static_cast<std::size_t>(obsDim());
  norm_.resize(obsDim(), 1);
  mask_.resize(maxIntruders(), 1);
  normalizer_.normalize(obs, {norm_.data(), d});
  intruderMaskOf(obs, {mask_.data(), static_cast<std::size_t>(maxIntruders())});
  return net_.forwardBatch(norm_, mask_, cache_);
}

void SetPolicyModel::logits(std::span<const float> obs, std::span<float> out) const {
  const Eigen::MatrixXf& z = forward(obs);
  std::copy(z.data(), z.data() + numActions(), out.begin());
}

void SetPolicyModel::batchLogits(std::span<const float> obs, int n, std::span<float> out) const {
  if (n <= 0) return;
  const auto d = static_cast<std::size_t>(obsDim());
  const auto k = static_cast<std::size_t>(maxIntruders());
  norm_.resize(obsDim(), n);
  mask_.resize(maxIntruders(), n);
  for (int i = 0; i < n; ++i) {
    const auto row = obs.subspan(static_cast<std::size_t>(i) * d, d);
    normalizer_.normalize(row, {norm_.col(i).data(), d});
    intruderMaskOf(row, {mask_.col(i).data(), k});
  }
  const Eigen::MatrixXf& z = net_.forwardBatch(norm_, mask_, cache_);
  const int a_dim = numActions();
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < a_dim; ++a) out[static_cast<std::size_t>(i) * a_dim + a] = z(a, i);
  }
}

void SetPolicyModel::attention(std::span<const float> obs, std::span<float> weights) const {
  forward(obs);
  const Eigen::MatrixXf& w = net_.attention(cache_);
  std::copy(w.data(), w.data() + maxIntruders(), weights.begin());
}

void SetPolicyModel::normalizedGradientWithWeights(std::span<const float> obs,
                                                   std::span<const float> out_weights,
                                                   std::span<float> grad) const {
  forward(obs);
  const Eigen::Map<const Eigen::MatrixXf> grad_out(out_weights.data(), numActions(), 1);
  std::fill(gparam_.begin(), gparam_.end(), 0.0f);
  net_.backward(cache_, grad_out, gparam_, &grad_in_);
  std::copy(grad_in_.data(), grad_in_.data() + obsDim(), grad.begin());
}

void SetPolicyModel::normalizedLogitGradient(std::span<const float> obs, int action,
                                             std::span<float> grad) const {
  std::vector<float> w(numActions(), 0.0f);
  w[action] = 1.0f;
  normalizedGradientWithWeights(obs, w, grad);
}

void SetPolicyModel::logitGradient(std::span<const float> obs, int action,
                                   std::span<float> grad) const {
  normalizedLogitGradient(obs, action, grad);
  normalizer_.chainGradient(obs, grad, grad);
}

void SetPolicyModel::logProbGradient(std::span<const float> obs, int action,
                                     std::span<float> grad) const {
  const std::vector<float> w = logProbWeights(*this, obs, action);
  normalizedGradientWithWeights(obs, w, grad);
  normalizer_.chainGradient(obs, grad, grad);
}

}  // namespace utm::xai
