#include "training/gae.h"

#include <cstddef>

namespace utm::training {

void computeGae(std::span<const float> rewards, std::span<const float> values,
                float bootstrap_value, double gamma, double lambda, std::span<float> advantages,
                std::span<float> returns) {
  const auto g = static_cast<float>(gamma);
  const auto gl = static_cast<float>(gamma * lambda);
  float next_value = bootstrap_value;
  float gae = 0.0f;
  for (std::size_t t = rewards.size(); t-- > 0;) {
    const float delta = rewards[t] + g * next_value - values[t];
    gae = delta + gl * gae;
    advantages[t] = gae;
    returns[t] = gae + values[t];
    next_value = values[t];
  }
}

}  // namespace utm::training
