#include "policy/actor.h"

#include <stdexcept>
#include <string>

#include "policy/categorical.h"

namespace utm::policy {

Actor::Actor(Mlp<float> policy, Normalizer normalizer)
    : policy_(std::move(policy)), normalizer_(std::move(normalizer)) {
  if (normalizer_.dim() != policy_.inputDim()) {
    throw std::invalid_argument("Actor: normalizer has " + std::to_string(normalizer_.dim()) +
                                " features but the policy takes " +
                                std::to_string(policy_.inputDim()));
  }
  obs_.resize(static_cast<std::size_t>(policy_.inputDim()));
  logits_.resize(static_cast<std::size_t>(policy_.outputDim()));
}

std::span<const float> Actor::logits(std::span<const float> raw_obs) {
  normalizer_.normalize(raw_obs, obs_);
  policy_.forward(obs_, logits_, ws_);
  return logits_;
}

int Actor::greedy(std::span<const float> raw_obs) { return argmax<float>(logits(raw_obs)); }

int Actor::sample(std::span<const float> raw_obs, utm::Rng& rng) {
  return policy::sample<float>(logits(raw_obs), rng);
}

void Actor::probabilities(std::span<const float> raw_obs, std::span<float> probs) {
  softmax<float>(logits(raw_obs), probs);
}

void Actor::greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs, std::span<int> actions) {
  batch_.resize(raw_obs.rows(), raw_obs.cols());
  for (Eigen::Index j = 0; j < raw_obs.cols(); ++j) {
    normalizer_.normalize({raw_obs.col(j).data(), static_cast<std::size_t>(raw_obs.rows())},
                          {batch_.col(j).data(), static_cast<std::size_t>(batch_.rows())});
  }
  const Eigen::MatrixXf& out = policy_.forwardBatch(batch_, cache_);
  for (Eigen::Index j = 0; j < out.cols(); ++j) {
    Eigen::Index best = 0;
    out.col(j).maxCoeff(&best);
    actions[static_cast<std::size_t>(j)] = static_cast<int>(best);
  }
}

}  // namespace utm::policy
