#include "xai/deletion_curve.h"

#include <random>
#include <stdexcept>
#include <string>

#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::xai {

namespace {
// Adds pi(a_ref) and greedy agreement along one deletion order to the accumulators.
void runOrder(const PolicyModel& model, std::span<const float> obs, int a_ref,
              std::span<const int> order, std::span<const float> baseline,
              std::vector<double>& prob_acc, std::vector<double>& agree_acc, double weight) {
  std::vector<float> x(obs.begin(), obs.end());
  const int d = static_cast<int>(order.size());
  for (int k = 0; k <= d; ++k) {
    if (k > 0) x[order[k - 1]] = baseline[order[k - 1]];
    const auto pi = actionProbabilities(model, x);
    prob_acc[k] += weight * pi[a_ref];
    agree_acc[k] += weight * (argmax(pi) == a_ref ? 1.0 : 0.0);
  }
}
}  // namespace

DeletionCurve deletionCurve(const PolicyModel& model, std::span<const Decision> decisions,
                            const AttributionMatrix& saliency, std::span<const float> baseline,
                            const DeletionOptions& options) {
  const int d = model.obsDim();
  if (saliency.rows != static_cast<int>(decisions.size()) || saliency.cols != d) {
    throw std::invalid_argument("deletionCurve: saliency matrix does not match decisions");
  }
  if (static_cast<int>(baseline.size()) != d) {
    throw std::invalid_argument("deletionCurve: baseline has " + std::to_string(baseline.size()) +
                                " values, expected " + std::to_string(d));
  }
  if (options.random_orders < 1 || options.max_decisions < 1) {
    throw std::invalid_argument("deletionCurve: random_orders and max_decisions must be >= 1");
  }
  const auto sample =
      sampleIndices(static_cast<int>(decisions.size()), options.max_decisions, options.seed);
  DeletionCurve r;
  r.decisions = static_cast<int>(sample.size());
  r.saliency_prob.assign(d + 1, 0.0);
  r.random_prob.assign(d + 1, 0.0);
  r.saliency_agreement.assign(d + 1, 0.0);
  r.random_agreement.assign(d + 1, 0.0);
  for (int k = 0; k <= d; ++k) r.fraction.push_back(static_cast<double>(k) / d);
  if (sample.empty()) return r;
  std::mt19937_64 rng(options.seed ^ 0x9E3779B97F4A7C15ULL);
  std::vector<int> perm(d);
  const double w_rand = 1.0 / options.random_orders;
  for (int i : sample) {
    const auto& dec = decisions[i];
    const int a_ref = greedyAction(model, dec.obs);
    const auto order = descendingOrder(saliency.row(i));
    runOrder(model, dec.obs, a_ref, order, baseline, r.saliency_prob, r.saliency_agreement, 1.0);
    for (int rep = 0; rep < options.random_orders; ++rep) {
      for (int j = 0; j < d; ++j) perm[j] = j;
      shuffleInPlace(perm, rng);
      runOrder(model, dec.obs, a_ref, perm, baseline, r.random_prob, r.random_agreement, w_rand);
    }
  }
  const double n = static_cast<double>(sample.size());
  for (auto* v : {&r.saliency_prob, &r.random_prob, &r.saliency_agreement, &r.random_agreement}) {
    for (double& x : *v) x /= n;
  }
  r.auc_saliency = trapezoidArea(r.fraction, r.saliency_prob);
  r.auc_random = trapezoidArea(r.fraction, r.random_prob);
  r.auc_saliency_agreement = trapezoidArea(r.fraction, r.saliency_agreement);
  r.auc_random_agreement = trapezoidArea(r.fraction, r.random_agreement);
  return r;
}

}  // namespace utm::xai
