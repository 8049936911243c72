#include "xai/consistency.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "xai/stats.h"

namespace utm::xai {

Consistency attributionConsistency(const AttributionMatrix& saliency,
                                   std::span<const Decision> decisions, int num_splits) {
  if (num_splits < 2) {
    throw std::invalid_argument("consistency: num_splits " + std::to_string(num_splits) + " < 2");
  }
  if (saliency.rows != static_cast<int>(decisions.size())) {
    throw std::invalid_argument("consistency: saliency rows " + std::to_string(saliency.rows) +
                                " != decisions " + std::to_string(decisions.size()));
  }
  std::vector<int> episodes;
  for (const auto& d : decisions) episodes.push_back(d.episode);
  std::sort(episodes.begin(), episodes.end());
  episodes.erase(std::unique(episodes.begin(), episodes.end()), episodes.end());
  const int e_n = static_cast<int>(episodes.size());
  if (e_n < num_splits) {
    throw std::invalid_argument("consistency: " + std::to_string(e_n) + " episodes for " +
                                std::to_string(num_splits) + " splits");
  }
  std::map<int, int> split_of;
  Consistency r;
  r.num_splits = num_splits;
  r.split_episodes.assign(num_splits, 0);
  for (int p = 0; p < e_n; ++p) {
    const int b = static_cast<int>(static_cast<long long>(p) * num_splits / e_n);
    split_of[episodes[p]] = b;
    r.split_episodes[b] += 1;
  }
  std::vector<std::vector<int>> rows(num_splits);
  for (int i = 0; i < static_cast<int>(decisions.size()); ++i) {
    rows[split_of[decisions[i].episode]].push_back(i);
  }
  for (int b = 0; b < num_splits; ++b) {
    r.split_decisions.push_back(static_cast<int>(rows[b].size()));
    r.split_means.push_back(saliency.columnMeans(rows[b]));
  }
  std::vector<double> rhos;
  for (int a = 0; a < num_splits; ++a) {
    for (int b = a + 1; b < num_splits; ++b) {
      const double rho = spearman(r.split_means[a], r.split_means[b]);
      r.pairs.push_back({a, b, rho});
      rhos.push_back(rho);
    }
  }
  const MeanStd ms = meanStd(rhos);
  r.mean = ms.mean;
  r.std = ms.std;
  return r;
}

}  // namespace utm::xai
