#include "xai/permutation_importance.h"

#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>

#include "xai/kl_divergence.h"
#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::xai {

PermutationImportance permutationImportance(const PolicyModel& model,
                                            std::span<const Decision> decisions,
                                            std::span<const double> mean_abs_saliency,
                                            const PermutationOptions& options) {
  if (options.repeats < 1 || options.max_decisions < 2) {
    throw std::invalid_argument("permutationImportance: repeats >= 1, max_decisions >= 2");
  }
  const int d = model.obsDim();
  const int k = model.numActions();
  const auto sample =
      sampleIndices(static_cast<int>(decisions.size()), options.max_decisions, options.seed);
  const int n = static_cast<int>(sample.size());
  PermutationImportance r;
  r.decisions = n;
  r.kl_mean.assign(d, 0.0);
  r.kl_std.assign(d, 0.0);
  r.flip_mean.assign(d, 0.0);
  r.flip_std.assign(d, 0.0);
  if (n < 2) return r;
  // Reference logits and greedy actions.
  std::vector<std::vector<float>> z_ref(n, std::vector<float>(k));
  std::vector<int> a_ref(n);
  for (int s = 0; s < n; ++s) {
    model.logits(decisions[sample[s]].obs, z_ref[s]);
    a_ref[s] =
        static_cast<int>(std::max_element(z_ref[s].begin(), z_ref[s].end()) - z_ref[s].begin());
  }
  std::mt19937_64 rng(options.seed);
  std::vector<int> perm(n);
  std::vector<float> x(d), z(k);
  for (int j = 0; j < d; ++j) {
    std::vector<double> kls, flips;
    for (int rep = 0; rep < options.repeats; ++rep) {
      for (int s = 0; s < n; ++s) perm[s] = s;
      shuffleInPlace(perm, rng);
      double kl_sum = 0.0;
      int flipped = 0;
      for (int s = 0; s < n; ++s) {
        const auto& obs = decisions[sample[s]].obs;
        x.assign(obs.begin(), obs.end());
        x[j] = decisions[sample[perm[s]]].obs[j];
        model.logits(x, z);
        kl_sum += klFromLogits(z_ref[s], z);
        if (std::max_element(z.begin(), z.end()) - z.begin() != a_ref[s]) ++flipped;
      }
      kls.push_back(kl_sum / n);
      flips.push_back(static_cast<double>(flipped) / n);
    }
    const MeanStd mk = meanStd(kls);
    const MeanStd mf = meanStd(flips);
    r.kl_mean[j] = mk.mean;
    r.kl_std[j] = mk.std;
    r.flip_mean[j] = mf.mean;
    r.flip_std[j] = mf.std;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool have = static_cast<int>(mean_abs_saliency.size()) == d && d >= 2;
  r.kendall_vs_saliency = have ? kendallTauB(r.kl_mean, mean_abs_saliency) : nan;
  r.spearman_vs_saliency = have ? spearman(r.kl_mean, mean_abs_saliency) : nan;
  return r;
}

}  // namespace utm::xai
