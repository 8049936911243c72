// Small differentiable policies with known answers for the XAI tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai::testing {

/// logits = W x + b, W is K x D row-major: d logit_a / d x_j = W[a][j] everywhere.
class LinearModel : public PolicyModel {
 public:
  LinearModel(int d, int k, std::vector<double> w, std::vector<double> b = {})
      : d_(d), k_(k), w_(std::move(w)), b_(b.empty() ? std::vector<double>(k, 0.0) : b) {}
  int obsDim() const override { return d_; }
  int numActions() const override { return k_; }
  void logits(std::span<const float> obs, std::span<float> out) const override {
    for (int a = 0; a < k_; ++a) {
      double z = b_[a];
      for (int j = 0; j < d_; ++j) z += w_[a * d_ + j] * obs[j];
      out[a] = static_cast<float>(z);
    }
  }
  void logitGradient(std::span<const float>, int action, std::span<float> grad) const override {
    for (int j = 0; j < d_; ++j) grad[j] = static_cast<float>(w_[action * d_ + j]);
  }
  double weight(int a, int j) const { return w_[a * d_ + j]; }

 private:
  int d_, k_;
  std::vector<double> w_, b_;
};

/// Linear model whose logits depend on feature `j` only: z_0 = c x_j, z_1 = -c x_j, others 0.
inline LinearModel oneFeatureModel(int d, int k, int j, double c) {
  std::vector<double> w(static_cast<std::size_t>(d) * k, 0.0);
  w[0 * d + j] = c;
  w[1 * d + j] = -c;
  return LinearModel(d, k, w);
}

/// One-hidden-layer tanh MLP with seeded Gaussian weights (nonlinear, analytic gradient).
class TanhMlp : public PolicyModel {
 public:
  TanhMlp(int d, int h, int k, std::uint64_t seed, double scale = 1.0) : d_(d), h_(h), k_(k) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    w1_.resize(static_cast<std::size_t>(h) * d);
    b1_.resize(h);
    w2_.resize(static_cast<std::size_t>(k) * h);
    for (auto& v : w1_) v = scale * n(rng) / std::sqrt(static_cast<double>(d));
    for (auto& v : b1_) v = 0.1 * n(rng);
    for (auto& v : w2_) v = scale * n(rng) / std::sqrt(static_cast<double>(h));
  }
  int obsDim() const override { return d_; }
  int numActions() const override { return k_; }
  void logits(std::span<const float> obs, std::span<float> out) const override {
    const auto hid = hidden(obs);
    for (int a = 0; a < k_; ++a) {
      double z = 0.0;
      for (int i = 0; i < h_; ++i) z += w2_[a * h_ + i] * hid[i];
      out[a] = static_cast<float>(z);
    }
  }
  void logitGradient(std::span<const float> obs, int action, std::span<float> grad) const override {
    const auto hid = hidden(obs);
    std::vector<double> g(d_, 0.0);
    for (int i = 0; i < h_; ++i) {
      const double back = w2_[action * h_ + i] * (1.0 - hid[i] * hid[i]);
      for (int j = 0; j < d_; ++j) g[j] += back * w1_[i * d_ + j];
    }
    for (int j = 0; j < d_; ++j) grad[j] = static_cast<float>(g[j]);
  }

 private:
  std::vector<double> hidden(std::span<const float> obs) const {
    std::vector<double> hid(h_);
    for (int i = 0; i < h_; ++i) {
      double s = b1_[i];
      for (int j = 0; j < d_; ++j) s += w1_[i * d_ + j] * obs[j];
      hid[i] = std::tanh(s);
    }
    return hid;
  }
  int d_, h_, k_;
  std::vector<double> w1_, b1_, w2_;
};

/// `episodes` x `steps` decisions with Gaussian observations (seeded), greedy actions of
/// `model`, probs from `model`, adversary distance decreasing from 60 m to 0 over an episode.
inline std::vector<Decision> syntheticDecisions(const PolicyModel& model, int episodes, int steps,
                                                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Decision> out;
  for (int e = 0; e < episodes; ++e) {
    for (int s = 0; s < steps; ++s) {
      Decision d;
      d.episode = e;
      d.step = s;
      d.obs.resize(model.obsDim());
      for (auto& v : d.obs) v = static_cast<float>(n(rng));
      d.probs = actionProbabilities(model, d.obs);
      d.action = argmax(d.probs);
      d.adversary_distance = 60.0 * (1.0 - static_cast<double>(s) / steps);
      out.push_back(std::move(d));
    }
  }
  return out;
}

}  // namespace utm::xai::testing
