#include "xai/entropy_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "xai/stats.h"

namespace utm::xai {

std::vector<double> defaultConfidenceThresholds() { return {0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99}; }

double entropy(std::span<const double> probs) {
  double h = 0.0;
  for (double p : probs) {
    if (p > 0.0) h -= p * std::log(p);
  }
  return std::max(h, 0.0);
}

double decisionTransparency(std::span<const Decision> decisions, int num_actions) {
  if (num_actions < 2) {
    throw std::invalid_argument("transparency needs >= 2 actions, got " +
                                std::to_string(num_actions));
  }
  if (decisions.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (const auto& d : decisions) sum += entropy(d.probs);
  const double mean_h = sum / static_cast<double>(decisions.size());
  return 1.0 - mean_h / std::log(static_cast<double>(num_actions));
}

double confidentRatio(std::span<const Decision> decisions, double threshold) {
  if (!(threshold > 0.0 && threshold <= 1.0)) {
    throw std::invalid_argument("confidence threshold " + std::to_string(threshold) +
                                " not in (0,1]");
  }
  if (decisions.empty()) return std::numeric_limits<double>::quiet_NaN();
  int confident = 0;
  for (const auto& d : decisions) {
    const double mx = *std::max_element(d.probs.begin(), d.probs.end());
    if (mx >= threshold) ++confident;
  }
  return static_cast<double>(confident) / static_cast<double>(decisions.size());
}

std::vector<ConfidencePoint> confidentRatioCurve(std::span<const Decision> decisions,
                                                 std::span<const double> thresholds) {
  std::vector<ConfidencePoint> out;
  for (double t : thresholds) out.push_back({t, confidentRatio(decisions, t)});
  return out;
}

std::vector<EntropyAtStep> entropyOverEpisode(std::span<const Decision> decisions) {
  std::map<int, std::vector<double>> ent;
  std::map<int, double> maxp;
  for (const auto& d : decisions) {
    ent[d.step].push_back(entropy(d.probs));
    maxp[d.step] += *std::max_element(d.probs.begin(), d.probs.end());
  }
  std::vector<EntropyAtStep> out;
  for (const auto& [step, hs] : ent) {
    const MeanStd ms = meanStd(hs);
    out.push_back({step, ms.n, ms.mean, ms.std, maxp[step] / ms.n});
  }
  return out;
}

}  // namespace utm::xai
