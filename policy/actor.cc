#include "policy/actor.h"

#include <stdexcept>
#include <string>

#include "policy/categorical.h"

namespace utm::policy {

Actor::Actor(Mlp<float> policy, Normalizer normalizer, DenseKernel kernel)
    : policy_(std::move(policy)), normalizer_(std::move(normalizer)) {
  if (normalizer_.dim() != policy_.inputDim()) {
    throw std::invalid_argument("Actor: normalizer has " + std::to_string(normalizer_.dim()) +
                                " features but the policy takes " +
                                std::to_string(policy_.inputDim()));
  }
  if (!denseKernelAvailable(kernel)) {
    throw std::invalid_argument(std::string("Actor: kernel ") + denseKernelName(kernel) +
                                " is not available on this CPU");
  }
  if (kernel == DenseKernel::kAvx2) packed_.emplace(policy_);
  obs_.resize(static_cast<std::size_t>(policy_.inputDim()));
  logits_.resize(static_cast<std::size_t>(policy_.outputDim()));
}

std::span<const float> Actor::logits(std::span<const float> raw_obs) {
  normalizer_.normalize(raw_obs, obs_);
  if (packed_) {
    packed_->forward(obs_, logits_);
  } else {
    policy_.forward(obs_, logits_, ws_);
  }
  return logits_;
}

int Actor::greedy(std::span<const float> raw_obs) { return argmax<float>(logits(raw_obs)); }

int Actor::sample(std::span<const float> raw_obs, utm::Rng& rng) {
  return policy::sample<float>(logits(raw_obs), rng);
}

void Actor::probabilities(std::span<const float> raw_obs, std::span<float> probs) {
  softmax<float>(logits(raw_obs), probs);
}

void Actor::greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs, std::span<int> actions,
                        DenseKernel kernel) {
  if (raw_obs.cols() == 0) return;
  batch_.resize(raw_obs.rows(), raw_obs.cols());
  for (Eigen::Index j = 0; j < raw_obs.cols(); ++j) {
    normalizer_.normalize({raw_obs.col(j).data(), static_cast<std::size_t>(raw_obs.rows())},
                          {batch_.col(j).data(), static_cast<std::size_t>(batch_.rows())});
  }
  // Layer by layer through the run-time dispatched dense kernel, ping-ponging two buffers.
  const Eigen::MatrixXf* in = &batch_;
  for (int l = 0; l < policy_.numLayers(); ++l) {
    Eigen::MatrixXf& a = layers_[static_cast<std::size_t>(l % 2)];
    const auto w = policy_.weight(l);
    a.resize(w.rows(), in->cols());
    denseAffine(w.data(), policy_.bias(l).data(), static_cast<int>(w.rows()),
                static_cast<int>(w.cols()), in->data(), static_cast<int>(in->cols()), a.data(),
                kernel);
    if (l + 1 < policy_.numLayers()) a = a.array().tanh();
    in = &a;
  }
  const Eigen::MatrixXf& out = *in;
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    Eigen::Index best = 0;
    out.col(j).maxCoeff(&best);
    actions[static_cast<std::size_t>(j)] = static_cast<int>(best);
  }
}

}  // namespace utm::policy
