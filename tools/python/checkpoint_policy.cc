#include "tools/python/checkpoint_policy.h"

#include <algorithm>
#include <stdexcept>

#include "utm/intruder_observation.h"

namespace utm::python {

CheckpointPolicy::CheckpointPolicy(const std::string& path)
    : checkpoint_(policy::loadCheckpoint(path)) {
  if (checkpoint_.shield) {
    // The shield searches the simulator state, which an observation alone does not carry.
    throw std::invalid_argument(path +
                                ": the checkpoint carries an evasion shield (utm shield), which "
                                "needs the simulator state; fly it from a scenario file with "
                                "utmsim.Env, or remove it with utm shield --remove");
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
  const int d = obsDim();
  if (n < 0 || obs.size() != static_cast<std::size_t>(n) * d ||
      actions.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("observations of " + std::to_string(obs.size()) + " values for " +
                                std::to_string(n) + " rows of " + std::to_string(d) + " inputs");
  }
  if (n == 0) return;
  // Row-major n x d is column-major d x n: one column per drone, as the actors take them.
  const Eigen::Map<const Eigen::MatrixXf> cols(obs.data(), d, n);
  if (mlp_) {
    mlp_->greedyBatch(cols, actions);
    return;
  }
  const int k = set_->maxIntruders();
  mask_.resize(k, n);
  for (int c = 0; c < n; ++c) {
    intruderMaskOf(obs.subspan(static_cast<std::size_t>(c) * d, static_cast<std::size_t>(d)),
                   {mask_.col(c).data(), static_cast<std::size_t>(k)});
  }
  set_->greedyBatch(cols, mask_, actions);
}

void CheckpointPolicy::actBatchAllowed(std::span<const float> obs, int n,
                                       std::span<const std::uint8_t> allowed,
                                       std::span<int> actions) {
  if (!set_) throw std::invalid_argument("allowed moves apply to set-network (fleet) policies");
  if (allowed.size() != static_cast<std::size_t>(std::max(n, 0))) {
    throw std::invalid_argument(std::to_string(allowed.size()) + " allowed-move masks for " +
                                std::to_string(n) + " rows");
  }
  actBatch(obs, n, actions);  // validates the sizes; fills mask_ and the actor's logits
  if (n == 0) return;
  const int d = obsDim();
  const Eigen::Map<const Eigen::MatrixXf> cols(obs.data(), d, n);
  set_->logitsBatch(cols, mask_, logits_);
  for (int c = 0; c < n; ++c) {
    if ((allowed[c] & ((1u << numActions()) - 1)) == 0) {
      throw std::invalid_argument("row " + std::to_string(c) + " allows no move");
    }
    int best = -1;
    for (int a = 0; a < numActions(); ++a) {
      if ((allowed[c] >> a & 1u) != 0 && (best < 0 || logits_(a, c) > logits_(best, c))) best = a;
    }
    actions[c] = best;
  }
}

}  // namespace utm::python
