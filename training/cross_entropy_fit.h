// Supervised fitting of a policy network's logits to action labels or distributions by minibatch
// cross-entropy
// with Adam: the fit of behaviour cloning (training/behaviour_cloning.h) and of the clairvoyant
// distillation (training/clairvoyant_distillation.h).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "policy/mlp.h"

namespace utm::training {

struct CrossEntropyFit {
  int epochs = 10;              ///< passes over the data, >= 1
  int minibatch = 256;          ///< samples per gradient step, >= 1
  double learning_rate = 1e-3;  ///< Adam step size, > 0
  std::uint64_t seed = 1;       ///< shuffles the minibatches
};

/// Greedy agreement of `net` with `labels` on the columns of `x`, in [0, 1] (0 for no data).
double greedyAgreement(const policy::Mlp<float>& net, const Eigen::MatrixXf& x,
                       const std::vector<int>& labels);

/// Fits the softmax of `net` (inputs x.rows(), one logit per action) to the target
/// distributions `targets` (one column per column of `x`, rows = actions, each column summing
/// to 1: one-hot for a hard label) with a fresh Adam state. Deterministic for a given seed.
void fitCrossEntropy(policy::Mlp<float>& net, const Eigen::MatrixXf& x,
                     const Eigen::MatrixXf& targets, const CrossEntropyFit& fit);

/// One-hot columns of `labels` over `actions` rows.
Eigen::MatrixXf oneHot(const std::vector<int>& labels, int actions);

}  // namespace utm::training
