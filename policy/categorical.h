// Categorical (softmax) action distribution over a policy network's logits.
//
// All functions are numerically stable (max-subtracted log-sum-exp) and allocation-free. They
// are templated on the scalar so the PPO loss can be checked in double precision; float and
// double are instantiated.
//
// Sampling: sample(logits, u) takes a uniform draw u in [0, 1) and inverts the CDF, so the
// caller owns the random source (e.g. utm::Rng::uniform(), or
// (std::mt19937_64() >> 11) * 0x1.0p-53); the overload taking utm::Rng& draws one uniform().
#pragma once

#include <span>

namespace utm {
class Rng;
}

namespace utm::policy {

/// probs = softmax(logits); sizes equal and >= 1. probs may alias logits.
template <typename Scalar>
void softmax(std::span<const Scalar> logits, std::span<Scalar> probs);

/// log_probs = log softmax(logits); sizes equal and >= 1. May alias.
template <typename Scalar>
void logSoftmax(std::span<const Scalar> logits, std::span<Scalar> log_probs);

/// log pi(action | logits); 0 <= action < logits.size().
template <typename Scalar>
Scalar logProb(std::span<const Scalar> logits, int action);

/// Entropy -sum p log p of softmax(logits) [nats], in [0, log(n)].
template <typename Scalar>
Scalar entropy(std::span<const Scalar> logits);

/// Index of the largest logit (the first one on ties).
template <typename Scalar>
int argmax(std::span<const Scalar> logits);

/// Action drawn from softmax(logits) by inverse CDF with a uniform u in [0, 1): the smallest a
/// with u < sum_{j<=a} p_j (the last action if rounding leaves u above the total).
template <typename Scalar>
int sample(std::span<const Scalar> logits, double u);

/// As sample(logits, u) with u = rng.uniform().
template <typename Scalar>
int sample(std::span<const Scalar> logits, utm::Rng& rng);

}  // namespace utm::policy
