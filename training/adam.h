// Adam optimiser (Kingma & Ba) over a flat parameter span, PyTorch semantics (bias-corrected
// moments, eps added outside the square root). State is a policy::AdamMoments so it can be
// stored in a checkpoint and training resumed exactly.
#pragma once

#include <cstddef>
#include <span>

#include "policy/checkpoint.h"

namespace utm::training {

struct AdamConfig {
  float beta1 = 0.9f;    ///< first-moment decay, in [0, 1)
  float beta2 = 0.999f;  ///< second-moment decay, in [0, 1)
  float eps = 1e-5f;     ///< denominator floor, > 0 (CleanRL's PPO uses 1e-5)
};

class Adam {
 public:
  Adam() = default;
  /// Optimiser for `num_params` parameters, moments zero.
  explicit Adam(std::size_t num_params, AdamConfig config = {});

  /// One update: params -= lr * mhat / (sqrt(vhat) + eps). Sizes == numParams(); lr >= 0.
  void step(std::span<float> params, std::span<const float> grad, float lr);

  std::size_t numParams() const { return state_.m.size(); }
  const policy::AdamMoments& state() const { return state_; }
  /// Restores saved moments; sizes must equal numParams() (throws std::invalid_argument).
  void setState(policy::AdamMoments state);

 private:
  AdamConfig config_;
  policy::AdamMoments state_;
};

}  // namespace utm::training
