#include "xai/decision.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "xai/policy_model.h"

namespace utm::xai {

void fillProbabilities(const PolicyModel& model, std::vector<Decision>& decisions) {
  for (auto& d : decisions) {
    if (d.probs.empty()) d.probs = actionProbabilities(model, d.obs);
  }
}

void validateDecisions(const PolicyModel& model, std::span<const Decision> decisions) {
  const auto fail = [](std::size_t i, const std::string& what) {
    throw std::invalid_argument("decision " + std::to_string(i) + ": " + what);
  };
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const Decision& d = decisions[i];
    if (d.episode < 0) fail(i, "episode " + std::to_string(d.episode) + " < 0");
    if (d.step < 0) fail(i, "step " + std::to_string(d.step) + " < 0");
    if (static_cast<int>(d.obs.size()) != model.obsDim()) {
      fail(i, "observation has " + std::to_string(d.obs.size()) + " values, expected " +
                  std::to_string(model.obsDim()));
    }
    for (std::size_t j = 0; j < d.obs.size(); ++j) {
      if (!std::isfinite(d.obs[j])) fail(i, "obs[" + std::to_string(j) + "] is not finite");
    }
    if (d.action < 0 || d.action >= model.numActions()) {
      fail(i, "action " + std::to_string(d.action) + " out of range");
    }
    if (static_cast<int>(d.probs.size()) != model.numActions()) {
      fail(i, "probs has " + std::to_string(d.probs.size()) + " values, expected " +
                  std::to_string(model.numActions()));
    }
    double sum = 0.0;
    for (double p : d.probs) {
      if (!(p >= 0.0 && p <= 1.0)) fail(i, "probability " + std::to_string(p) + " not in [0,1]");
      sum += p;
    }
    if (std::abs(sum - 1.0) > 1e-3) fail(i, "probabilities sum to " + std::to_string(sum));
  }
}

std::vector<float> meanObservation(std::span<const Decision> decisions, int obs_dim) {
  std::vector<double> acc(obs_dim, 0.0);
  for (const auto& d : decisions) {
    for (int j = 0; j < obs_dim; ++j) acc[j] += d.obs[j];
  }
  std::vector<float> out(obs_dim, 0.0f);
  if (!decisions.empty()) {
    for (int j = 0; j < obs_dim; ++j) out[j] = static_cast<float>(acc[j] / decisions.size());
  }
  return out;
}

}  // namespace utm::xai
