#include "tools/python/checkpoint_policy.h"

#include <algorithm>
#include <stdexcept>

#include "policy/collision_guard.h"
#include "utm/intruder_observation.h"

namespace utm::python {

CheckpointPolicy::CheckpointPolicy(const std::string& path)
    : checkpoint_(policy::loadCheckpoint(path)) {
  if (checkpoint_.shield || checkpoint_.predictive_shield) {
    // Both shields search the simulator state, which an observation alone does not carry.
    throw std::invalid_argument(
        path + ": the checkpoint carries " +
        (checkpoint_.shield ? "an evasion shield (utm shield)"
                            : "a predictive shield (utm shield --predictive)") +
        ", which needs the simulator state; fly it from a scenario file with utmsim.Env, or "
        "remove it with utm shield --remove (policy/hero_robust.ckpt is the shipped final "
        "Hero's network without its shield)");
  }
  if (checkpoint_.isSetNetwork()) {
    if (!checkpoint_.set_policy) {
      throw std::invalid_argument(path + ": the checkpoint holds no set-network policy");
    }
    set_ = std::make_unique<policy::FleetActor>(*checkpoint_.set_policy, checkpoint_.normalizer);
  } else {
    mlp_ = std::make_unique<policy::Actor>(checkpoint_.policy, checkpoint_.normalizer);
  }
}

int CheckpointPolicy::act(std::span<const float> obs) {
  if (obs.size() != static_cast<std::size_t>(obsDim())) {
    throw std::invalid_argument("observation of " + std::to_string(obs.size()) +
                                " values for a policy of " + std::to_string(obsDim()) + " inputs");
  }
  if (mlp_) return mlp_->greedy(obs);
  int action = 0;
  actBatch(obs, 1, {&action, 1});
  return action;
}

void CheckpointPolicy::actBatch(std::span<const float> obs, int n, std::span<int> actions) {
  checkSizes(obs, n, actions);
  if (n == 0) return;
  // Row-major n x d is column-major d x n: one column per drone, as the actors take them.
  const Eigen::Map<const Eigen::MatrixXf> cols(obs.data(), obsDim(), n);
  if (mlp_) {
    mlp_->greedyBatch(cols, actions);
    return;
  }
  fillSlotMasks(obs, n);
  set_->greedyBatch(cols, mask_, actions);
}

void CheckpointPolicy::checkSizes(std::span<const float> obs, int n,
                                  std::span<const int> actions) const {
  const int d = obsDim();
  if (n < 0 || obs.size() != static_cast<std::size_t>(n) * d ||
      actions.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("observations of " + std::to_string(obs.size()) + " values for " +
                                std::to_string(n) + " rows of " + std::to_string(d) + " inputs");
  }
}

void CheckpointPolicy::fillSlotMasks(std::span<const float> obs, int n) {
  const int d = obsDim();
  const int k = set_->maxIntruders();
  mask_.resize(k, n);
  for (int c = 0; c < n; ++c) {
    intruderMaskOf(obs.subspan(static_cast<std::size_t>(c) * d, static_cast<std::size_t>(d)),
                   {mask_.col(c).data(), static_cast<std::size_t>(k)});
  }
}

void CheckpointPolicy::actBatchAllowed(std::span<const float> obs, int n,
                                       std::span<const std::uint8_t> allowed,
                                       std::span<int> actions) {
  if (!set_) throw std::invalid_argument("allowed moves apply to set-network (fleet) policies");
  if (allowed.size() != static_cast<std::size_t>(std::max(n, 0))) {
    throw std::invalid_argument(std::to_string(allowed.size()) + " allowed-move masks for " +
                                std::to_string(n) + " rows");
  }
  checkSizes(obs, n, actions);
  if (n == 0) return;
  fillSlotMasks(obs, n);
  const Eigen::Map<const Eigen::MatrixXf> cols(obs.data(), obsDim(), n);
  set_->logitsBatch(cols, mask_, logits_);
  const auto rows = static_cast<std::size_t>(logits_.rows());
  for (int c = 0; c < n; ++c) {
    actions[c] = policy::maskedArgmax({logits_.col(c).data(), rows}, allowed[c]);
    if (actions[c] < 0) throw std::invalid_argument("row " + std::to_string(c) + " allows no move");
  }
}

}  // namespace utm::python
