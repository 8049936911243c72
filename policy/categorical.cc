#include "policy/categorical.h"

#include <algorithm>
#include <cmath>

#include "utm/rng.h"

namespace utm::policy {
namespace {

template <typename Scalar>
Scalar maxOf(std::span<const Scalar> x) {
  return *std::max_element(x.begin(), x.end());
}

template <typename Scalar>
Scalar logSumExp(std::span<const Scalar> x) {
  const Scalar m = maxOf(x);
  Scalar s = 0;
  for (Scalar v : x) s += std::exp(v - m);
  return m + std::log(s);
}

}  // namespace

template <typename Scalar>
void softmax(std::span<const Scalar> logits, std::span<Scalar> probs) {
  const Scalar m = maxOf(logits);
  Scalar s = 0;
  for (std::size_t i = 0; i < logits.size(); ++i) {
    probs[i] = std::exp(logits[i] - m);
    s += probs[i];
  }
  const Scalar inv = Scalar(1) / s;
  for (std::size_t i = 0; i < logits.size(); ++i) probs[i] *= inv;
}

template <typename Scalar>
void logSoftmax(std::span<const Scalar> logits, std::span<Scalar> log_probs) {
  const Scalar lse = logSumExp(logits);
  for (std::size_t i = 0; i < logits.size(); ++i) log_probs[i] = logits[i] - lse;
}

template <typename Scalar>
Scalar logProb(std::span<const Scalar> logits, int action) {
  return logits[static_cast<std::size_t>(action)] - logSumExp(logits);
}

template <typename Scalar>
Scalar entropy(std::span<const Scalar> logits) {
  const Scalar lse = logSumExp(logits);
  Scalar h = 0;
  for (Scalar v : logits) {
    const Scalar lp = v - lse;
    h -= std::exp(lp) * lp;
  }
  return std::max(h, Scalar(0));
}

template <typename Scalar>
int argmax(std::span<const Scalar> logits) {
  return static_cast<int>(std::max_element(logits.begin(), logits.end()) - logits.begin());
}

template <typename Scalar>
int sample(std::span<const Scalar> logits, double u) {
  const Scalar m = maxOf(logits);
  double total = 0.0;
  for (Scalar v : logits) total += std::exp(static_cast<double>(v - m));
  const double target = u * total;
  double cum = 0.0;
  for (std::size_t i = 0; i < logits.size(); ++i) {
    cum += std::exp(static_cast<double>(logits[i] - m));
    if (target < cum) return static_cast<int>(i);
  }
  return static_cast<int>(logits.size()) - 1;
}

template <typename Scalar>
int sample(std::span<const Scalar> logits, utm::Rng& rng) {
  return sample(logits, rng.uniform());
}

#define UTM_INSTANTIATE_CATEGORICAL(S)                           \
  template void softmax<S>(std::span<const S>, std::span<S>);    \
  template void logSoftmax<S>(std::span<const S>, std::span<S>); \
  template S logProb<S>(std::span<const S>, int);                \
  template S entropy<S>(std::span<const S>);                     \
  template int argmax<S>(std::span<const S>);                    \
  template int sample<S>(std::span<const S>, double);            \
  template int sample<S>(std::span<const S>, utm::Rng&);
UTM_INSTANTIATE_CATEGORICAL(float)
UTM_INSTANTIATE_CATEGORICAL(double)
#undef UTM_INSTANTIATE_CATEGORICAL

}  // namespace utm::policy
