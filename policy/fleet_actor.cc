#include "policy/fleet_actor.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "policy/categorical.h"

namespace utm::policy {

FleetActor::FleetActor(IntruderSetNet<float> policy, Normalizer normalizer)
    : policy_(std::move(policy)), normalizer_(std::move(normalizer)) {
  if (policy_.outputDim() == 0) throw std::invalid_argument("FleetActor: the policy is empty");
  if (normalizer_.dim() != policy_.inputDim()) {
    throw std::invalid_argument("FleetActor: normalizer has " + std::to_string(normalizer_.dim()) +
                                " features but the policy takes " +
                                std::to_string(policy_.inputDim()));
  }
}

const Eigen::MatrixXf& FleetActor::forward(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                                           const Eigen::Ref<const Eigen::MatrixXf>& mask) {
  if (raw_obs.rows() != obsDim()) {
    throw std::invalid_argument("FleetActor: observations have " + std::to_string(raw_obs.rows()) +
                                " rows, the policy takes " + std::to_string(obsDim()));
  }
  normalized_.resize(raw_obs.rows(), raw_obs.cols());
  const auto rows = static_cast<std::size_t>(raw_obs.rows());
  for (Eigen::Index j = 0; j < raw_obs.cols(); ++j) {
    normalizer_.normalize({raw_obs.col(j).data(), rows}, {normalized_.col(j).data(), rows});
  }
  return policy_.forwardBatch(normalized_, mask, cache_);
}

void FleetActor::logitsBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                             const Eigen::Ref<const Eigen::MatrixXf>& mask,
                             Eigen::MatrixXf& logits) {
  logits = forward(raw_obs, mask);
}

void FleetActor::greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                             const Eigen::Ref<const Eigen::MatrixXf>& mask,
                             std::span<int> actions) {
  if (actions.size() != static_cast<std::size_t>(raw_obs.cols())) {
    throw std::invalid_argument("FleetActor: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(raw_obs.cols()) + " observations");
  }
  const Eigen::MatrixXf& logits = forward(raw_obs, mask);
  const auto n = static_cast<std::size_t>(logits.rows());
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    actions[static_cast<std::size_t>(j)] = argmax<float>({logits.col(j).data(), n});
  }
}

}  // namespace utm::policy
