#include "xai/intruder_attribution.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "utm/intruder_observation.h"

namespace utm::xai {

std::vector<IntruderAttribution> intruderAttributions(const SetPolicyModel& model,
                                                      std::span<const Decision> decisions) {
  const int k_max = model.maxIntruders();
  const auto d = static_cast<std::size_t>(model.obsDim());
  std::vector<float> mask(k_max), weights(k_max), grad(d);
  std::vector<IntruderAttribution> out;
  out.reserve(decisions.size());
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const std::vector<float>& obs = decisions[i].obs;
    if (obs.size() != d) {
      throw std::invalid_argument("intruderAttributions: decision " + std::to_string(i) + " has " +
                                  std::to_string(obs.size()) + " features, the model takes " +
                                  std::to_string(d));
    }
    IntruderAttribution r;
    r.action = greedyAction(model, obs);
    intruderMaskOf(obs, mask);
    model.attention(obs, weights);
    model.normalizedLogitGradient(obs, r.action, grad);

    r.attention.assign(k_max, 0.0);
    r.gradient.assign(k_max, 0.0);
    double total = 0.0;
    for (int k = 0; k < k_max; ++k) {
      if (mask[k] <= 0.5f) continue;
      ++r.valid_slots;
      r.attention[k] = weights[k];
      const std::size_t first = kFleetOwnDim + static_cast<std::size_t>(k) * kFleetIntruderDim;
      for (int f = 0; f < kFleetIntruderDim; ++f) r.gradient[k] += std::abs(grad[first + f]);
      total += r.gradient[k];
    }
    if (r.valid_slots > 0) r.max_attention_slot = argmax(r.attention);
    if (total > 0.0) {
      for (double& g : r.gradient) g /= total;
      r.max_gradient_slot = argmax(r.gradient);
    }
    out.push_back(std::move(r));
  }
  return out;
}

IntruderAttributionSummary summariseIntruderAttributions(
    std::span<const IntruderAttribution> attributions) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  IntruderAttributionSummary s;
  s.decisions = static_cast<int>(attributions.size());
  double slots = 0.0, attention0 = 0.0, top0 = 0.0, agree = 0.0;
  for (const IntruderAttribution& r : attributions) {
    slots += r.valid_slots;
    if (r.valid_slots == 0) continue;
    ++s.decisions_with_intruders;
    attention0 += r.attention[0];
    top0 += r.max_attention_slot == 0 ? 1.0 : 0.0;
    agree += r.max_gradient_slot == r.max_attention_slot ? 1.0 : 0.0;
  }
  s.mean_valid_slots = s.decisions > 0 ? slots / s.decisions : kNaN;
  const double n = s.decisions_with_intruders;
  s.mean_attention_slot0 = n > 0 ? attention0 / n : kNaN;
  s.top_attention_is_slot0 = n > 0 ? top0 / n : kNaN;
  s.gradient_agrees_with_attention = n > 0 ? agree / n : kNaN;
  return s;
}

}  // namespace utm::xai
