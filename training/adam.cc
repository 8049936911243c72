#include "training/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace utm::training {

Adam::Adam(std::size_t num_params, AdamConfig config) : config_(config) {
  state_.m.assign(num_params, 0.0f);
  state_.v.assign(num_params, 0.0f);
}

void Adam::step(std::span<float> params, std::span<const float> grad, float lr) {
  state_.step += 1;
  const double t = static_cast<double>(state_.step);
  const auto bc1 = static_cast<float>(1.0 - std::pow(static_cast<double>(config_.beta1), t));
  const auto bc2 = static_cast<float>(1.0 - std::pow(static_cast<double>(config_.beta2), t));
  const float step_size = lr / bc1;
  const float inv_sqrt_bc2 = 1.0f / std::sqrt(bc2);
  const float b1 = config_.beta1, b2 = config_.beta2, eps = config_.eps;
  float* m = state_.m.data();
  float* v = state_.v.data();
  const std::size_t n = params.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float g = grad[i];
    m[i] = b1 * m[i] + (1.0f - b1) * g;
    v[i] = b2 * v[i] + (1.0f - b2) * g * g;
    params[i] -= step_size * m[i] / (std::sqrt(v[i]) * inv_sqrt_bc2 + eps);
  }
}

void Adam::setState(policy::AdamMoments state) {
  if (state.m.size() != numParams() || state.v.size() != numParams()) {
    throw std::invalid_argument("Adam: state has " + std::to_string(state.m.size()) + "/" +
                                std::to_string(state.v.size()) + " moments, expected " +
                                std::to_string(numParams()));
  }
  state_ = std::move(state);
}

}  // namespace utm::training
