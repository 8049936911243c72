#include "policy/fleet_actor.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "policy/categorical.h"
#include "utm/parallel_chunks.h"

namespace utm::policy {

FleetActor::FleetActor(IntruderSetNet<float> policy, Normalizer normalizer)
    : policy_(std::move(policy)), normalizer_(std::move(normalizer)), workers_(1) {
  if (policy_.outputDim() == 0) throw std::invalid_argument("FleetActor: the policy is empty");
  if (normalizer_.dim() != policy_.inputDim()) {
    throw std::invalid_argument("FleetActor: normalizer has " + std::to_string(normalizer_.dim()) +
                                " features but the policy takes " +
                                std::to_string(policy_.inputDim()));
  }
}

void FleetActor::setThreads(int threads) {
  threads_ = checkedThreads(threads, "FleetActor");
  workers_.resize(static_cast<std::size_t>(threads));
}

void FleetActor::forwardChunk(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                              const Eigen::Ref<const Eigen::MatrixXf>& mask, Eigen::Index start,
                              Eigen::Index n, Worker& worker) {
  const auto rows = static_cast<std::size_t>(raw_obs.rows());
  if (worker.normalized.rows() != raw_obs.rows()) worker.normalized.resize(raw_obs.rows(), kChunk);
  for (Eigen::Index j = 0; j < n; ++j) {
    normalizer_.normalize({raw_obs.col(start + j).data(), rows},
                          {worker.normalized.col(j).data(), rows});
  }
  setNetInfer(policy_, worker.normalized.leftCols(n), mask.middleCols(start, n),
              logits_.middleCols(start, n), attention_.middleCols(start, n), worker.net);
}

void FleetActor::forward(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                         const Eigen::Ref<const Eigen::MatrixXf>& mask) {
  if (raw_obs.rows() != obsDim()) {
    throw std::invalid_argument("FleetActor: observations have " + std::to_string(raw_obs.rows()) +
                                " rows, the policy takes " + std::to_string(obsDim()));
  }
  if (mask.rows() != maxIntruders() || mask.cols() != raw_obs.cols()) {
    throw std::invalid_argument(
        "FleetActor: mask is " + std::to_string(mask.rows()) + "x" + std::to_string(mask.cols()) +
        ", expected " + std::to_string(maxIntruders()) + "x" + std::to_string(raw_obs.cols()));
  }
  batch_ = raw_obs.cols();
  if (logits_.cols() < batch_) {
    const Eigen::Index cols = std::max(batch_, 2 * logits_.cols());
    logits_.resize(numActions(), cols);
    attention_.resize(maxIntruders(), cols);
  }
  forEachChunk(static_cast<std::size_t>(batch_), kChunk, threads_,
               [&](int worker, std::size_t begin, std::size_t end) {
                 forwardChunk(raw_obs, mask, static_cast<Eigen::Index>(begin),
                              static_cast<Eigen::Index>(end - begin),
                              workers_[static_cast<std::size_t>(worker)]);
               });
}

void FleetActor::logitsBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                             const Eigen::Ref<const Eigen::MatrixXf>& mask,
                             Eigen::MatrixXf& logits) {
  forward(raw_obs, mask);
  logits = logits_.leftCols(batch_);
}

void FleetActor::greedyBatch(const Eigen::Ref<const Eigen::MatrixXf>& raw_obs,
                             const Eigen::Ref<const Eigen::MatrixXf>& mask,
                             std::span<int> actions) {
  if (actions.size() != static_cast<std::size_t>(raw_obs.cols())) {
    throw std::invalid_argument("FleetActor: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(raw_obs.cols()) + " observations");
  }
  forward(raw_obs, mask);
  const auto n = static_cast<std::size_t>(logits_.rows());
  for (Eigen::Index j = 0; j < batch_; ++j) {
    actions[static_cast<std::size_t>(j)] = argmax<float>({logits_.col(j).data(), n});
  }
}

}  // namespace utm::policy
