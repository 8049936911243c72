#include "xai/action_distance.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace utm::xai {

std::vector<double> defaultDistanceEdges() {
  std::vector<double> e;
  for (int k = 0; k <= 10; ++k) e.push_back(5.0 * k);
  e.push_back(std::numeric_limits<double>::infinity());
  return e;
}

int binIndex(std::span<const double> edges, double x) {
  if (!std::isfinite(x)) return -1;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    if (x >= edges[k] && x < edges[k + 1]) return static_cast<int>(k);
  }
  return -1;
}

ActionDistance actionVsDistance(std::span<const Decision> decisions, int num_actions,
                                std::span<const double> edges) {
  if (edges.size() < 2) throw std::invalid_argument("need >= 2 distance bin edges");
  if (!std::isfinite(edges[0])) throw std::invalid_argument("first distance edge not finite");
  for (std::size_t k = 1; k < edges.size(); ++k) {
    if (!(edges[k] > edges[k - 1])) {
      throw std::invalid_argument("distance edges not increasing at " + std::to_string(edges[k]));
    }
  }
  if (num_actions < 1) throw std::invalid_argument("num_actions < 1");
  ActionDistance r;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    r.bins.push_back({edges[k], edges[k + 1], 0, std::vector<double>(num_actions, 0.0),
                      std::vector<double>(num_actions, 0.0)});
  }
  for (const auto& d : decisions) {
    const int b = binIndex(edges, d.adversary_distance);
    if (b < 0) {
      ++r.excluded;
      continue;
    }
    auto& bin = r.bins[b];
    bin.count += 1;
    bin.action_freq[d.action] += 1.0;
    for (int a = 0; a < num_actions && a < static_cast<int>(d.probs.size()); ++a) {
      bin.mean_prob[a] += d.probs[a];
    }
  }
  for (auto& bin : r.bins) {
    if (bin.count == 0) continue;
    for (int a = 0; a < num_actions; ++a) {
      bin.action_freq[a] /= bin.count;
      bin.mean_prob[a] /= bin.count;
    }
  }
  return r;
}

}  // namespace utm::xai
