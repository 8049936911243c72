#include "xai/kl_divergence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "xai/action_distance.h"
#include "xai/stats.h"

namespace utm::xai {

double klDivergence(std::span<const double> p, std::span<const double> q) {
  if (p.size() != q.size()) throw std::invalid_argument("klDivergence: size mismatch");
  double kl = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    if (p[a] <= 0.0) continue;
    if (q[a] <= 0.0) return std::numeric_limits<double>::infinity();
    kl += p[a] * (std::log(p[a]) - std::log(q[a]));
  }
  return std::max(kl, 0.0);
}

double klFromLogits(std::span<const float> zp, std::span<const float> zq) {
  std::vector<double> lp(zp.size()), lq(zq.size());
  logSoftmax(zp, lp);
  logSoftmax(zq, lq);
  double kl = 0.0;
  for (std::size_t a = 0; a < zp.size(); ++a) kl += std::exp(lp[a]) * (lp[a] - lq[a]);
  return std::max(kl, 0.0);
}

PolicyDivergence policyDivergence(const PolicyModel& policy, const PolicyModel& baseline,
                                  std::span<const Decision> decisions,
                                  std::span<const double> distance_edges) {
  if (policy.obsDim() != baseline.obsDim() || policy.numActions() != baseline.numActions()) {
    throw std::invalid_argument("policyDivergence: policy and baseline shapes differ");
  }
  PolicyDivergence r;
  r.states = static_cast<int>(decisions.size());
  const int k = policy.numActions();
  std::vector<float> zp(k), zq(k);
  const std::size_t nb = distance_edges.size() >= 2 ? distance_edges.size() - 1 : 0;
  r.bin_edges.assign(distance_edges.begin(), distance_edges.end());
  std::vector<double> bin_sum(nb, 0.0);
  r.by_distance_count.assign(nb, 0);
  int disagree = 0;
  for (const auto& d : decisions) {
    policy.logits(d.obs, zp);
    baseline.logits(d.obs, zq);
    const double kl = klFromLogits(zp, zq);
    r.per_state.push_back(kl);
    if (std::max_element(zp.begin(), zp.end()) - zp.begin() !=
        std::max_element(zq.begin(), zq.end()) - zq.begin()) {
      ++disagree;
    }
    const int b = nb > 0 ? binIndex(distance_edges, d.adversary_distance) : -1;
    if (b >= 0) {
      bin_sum[b] += kl;
      r.by_distance_count[b] += 1;
    }
  }
  r.by_distance.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    r.by_distance[b] = r.by_distance_count[b] > 0 ? bin_sum[b] / r.by_distance_count[b]
                                                  : std::numeric_limits<double>::quiet_NaN();
  }
  if (r.states > 0) {
    const MeanStd ms = meanStd(r.per_state);
    r.mean = ms.mean;
    r.std = ms.std;
    r.median = percentile(r.per_state, 0.5);
    r.max = *std::max_element(r.per_state.begin(), r.per_state.end());
    r.greedy_disagreement = static_cast<double>(disagree) / r.states;
  }
  return r;
}

}  // namespace utm::xai
