#include "xai/policy_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace utm::xai {

void PolicyModel::logProbGradient(std::span<const float> obs, int action,
                                  std::span<float> grad) const {
  const int k = numActions();
  const int d = obsDim();
  std::vector<float> logit(k);
  logits(obs, logit);
  std::vector<double> pi(k);
  softmax(logit, pi);
  std::vector<double> acc(d, 0.0);
  std::vector<float> g(d);
  for (int b = 0; b < k; ++b) {
    logitGradient(obs, b, g);
    const double w = (b == action ? 1.0 : 0.0) - pi[b];
    for (int j = 0; j < d; ++j) acc[j] += w * g[j];
  }
  for (int j = 0; j < d; ++j) grad[j] = static_cast<float>(acc[j]);
}

void PolicyModel::batchLogits(std::span<const float> obs, int n, std::span<float> out) const {
  const std::size_t d = static_cast<std::size_t>(obsDim());
  const std::size_t k = static_cast<std::size_t>(numActions());
  for (int i = 0; i < n; ++i) {
    logits(obs.subspan(static_cast<std::size_t>(i) * d, d),
           out.subspan(static_cast<std::size_t>(i) * k, k));
  }
}

void softmax(std::span<const float> logits, std::span<double> probs) {
  double mx = logits[0];
  for (float v : logits) mx = std::max(mx, static_cast<double>(v));
  double sum = 0.0;
  for (std::size_t i = 0; i < logits.size(); ++i) {
    probs[i] = std::exp(static_cast<double>(logits[i]) - mx);
    sum += probs[i];
  }
  for (std::size_t i = 0; i < logits.size(); ++i) probs[i] /= sum;
}

void logSoftmax(std::span<const float> logits, std::span<double> log_probs) {
  double mx = logits[0];
  for (float v : logits) mx = std::max(mx, static_cast<double>(v));
  double sum = 0.0;
  for (float v : logits) sum += std::exp(static_cast<double>(v) - mx);
  const double lse = mx + std::log(sum);
  for (std::size_t i = 0; i < logits.size(); ++i) {
    log_probs[i] = static_cast<double>(logits[i]) - lse;
  }
}

std::vector<double> actionProbabilities(const PolicyModel& model, std::span<const float> obs) {
  std::vector<float> logit(model.numActions());
  model.logits(obs, logit);
  std::vector<double> pi(logit.size());
  softmax(logit, pi);
  return pi;
}

int argmax(std::span<const double> values) {
  return static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
}

int greedyAction(const PolicyModel& model, std::span<const float> obs) {
  std::vector<float> logit(model.numActions());
  model.logits(obs, logit);
  return static_cast<int>(std::max_element(logit.begin(), logit.end()) - logit.begin());
}

std::vector<float> logProbWeights(const PolicyModel& model, std::span<const float> obs,
                                  int action) {
  std::vector<float> z(static_cast<std::size_t>(model.numActions()));
  model.logits(obs, z);
  std::vector<double> pi(z.size());
  softmax(z, pi);
  std::vector<float> w(z.size());
  for (std::size_t a = 0; a < z.size(); ++a) {
    w[a] = static_cast<float>((static_cast<int>(a) == action ? 1.0 : 0.0) - pi[a]);
  }
  return w;
}

}  // namespace utm::xai
