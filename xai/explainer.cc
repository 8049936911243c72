#include "xai/explainer.h"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace utm::xai {

namespace {
std::uint64_t derive(std::uint64_t master, std::uint64_t salt) {
  // splitmix64 of master + salt: decorrelated per-method seeds from one master seed.
  std::uint64_t z = master + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace

ExplainReport explain(const ExplainInput& input, const ExplainOptions& options_in) {
  if (input.policy == nullptr) throw std::invalid_argument("explain: no policy");
  const PolicyModel& model = *input.policy;
  ExplainOptions options = options_in;
  std::uint64_t rand_seed = 19;
  if (options.seed != 0) {
    options.partial_dependence.seed = derive(options.seed, 1);
    options.ig.seed = derive(options.seed, 2);
    options.deletion.seed = derive(options.seed, 3);
    options.permutation.seed = derive(options.seed, 4);
    rand_seed = derive(options.seed, 5);
  }
  options.ig.target = options.target;

  ExplainReport r;
  r.policy_name = input.policy_name;
  r.scenario = input.scenario;
  r.features = input.features.empty() ? genericFeatures(model.obsDim()) : input.features;
  validateFeatures(r.features, model.obsDim());
  r.action_names = input.action_names;
  if (r.action_names.empty()) {
    for (int a = 0; a < model.numActions(); ++a) {
      std::string name = "a";
      name += std::to_string(a);
      r.action_names.push_back(name);
    }
  }
  if (static_cast<int>(r.action_names.size()) != model.numActions()) {
    throw std::invalid_argument("explain: " + std::to_string(r.action_names.size()) +
                                " action names for " + std::to_string(model.numActions()) +
                                " actions");
  }
  std::vector<Decision> decisions = input.decisions;
  fillProbabilities(model, decisions);
  validateDecisions(model, decisions);
  if (decisions.empty()) throw std::invalid_argument("explain: no decisions");
  r.target = options.target;
  r.decisions = static_cast<int>(decisions.size());
  std::set<int> eps;
  for (const auto& d : decisions) eps.insert(d.episode);
  r.episodes = static_cast<int>(eps.size());
  r.outcomes = input.outcomes;

  // (1), (2) saliency and groups.
  AttributionMatrix sal = saliencyMatrix(model, decisions, options.target);
  r.saliency_scale = options.saliency_scale;
  r.raw_mean_abs = sal.columnMeans();
  r.feature_std = featureStd(decisions, model.obsDim());
  std::vector<double> scale;  // empty = raw
  if (options.saliency_scale == AttributionScale::kFeatureStd) scale = r.feature_std;
  if (options.saliency_scale == AttributionScale::kInputScale) scale = model.inputScale();
  if (!scale.empty()) scaleColumns(sal, scale);
  r.saliency = summariseSaliency(sal);
  r.groups = groupSaliency(r.features, r.saliency.mean_abs);
  // (3) action vs distance.
  r.action_distance = actionVsDistance(decisions, model.numActions(), options.distance_edges);
  // (4) KL from the baseline.
  if (input.baseline != nullptr) {
    r.kl = policyDivergence(model, *input.baseline, decisions, options.distance_edges);
  }
  // (5), (6).
  r.trajectory = input.trajectory;
  r.training_log = input.training_log;
  if (!input.training_log.empty()) {
    r.training = analyseTrainingLog(input.training_log, options.training_window);
  }
  // (7) PD / ICE.
  std::vector<int> pd_features = options.pd_features;
  if (pd_features.empty()) {
    const int k = std::min<int>(options.pd_top_k, model.obsDim());
    pd_features.assign(r.saliency.order.begin(), r.saliency.order.begin() + k);
  }
  for (int f : pd_features) {
    r.partial_dependence.push_back(
        partialDependence(model, decisions, f, options.partial_dependence));
  }
  // (8) entropy over the episode, Table III transparency and confident ratio.
  r.entropy_steps = entropyOverEpisode(decisions);
  double hsum = 0.0;
  for (const auto& d : decisions) hsum += entropy(d.probs);
  r.mean_entropy = hsum / decisions.size();
  r.transparency = decisionTransparency(decisions, model.numActions());
  r.confidence_threshold = options.confidence_threshold;
  r.confident_ratio = confidentRatio(decisions, options.confidence_threshold);
  r.confident_curve = confidentRatioCurve(decisions, options.confidence_thresholds);
  // (9) latency.
  r.latency = policyLatency(model, decisions, options.latency_warmup, options.latency_trials);
  // (10) consistency.
  r.consistency = attributionConsistency(sal, decisions, options.num_splits);
  // Sanity checks.
  r.ig = integratedGradientsSummary(model, decisions, r.saliency.mean_abs, options.ig);
  if (!input.randomised.empty()) {
    r.randomisation = randomisationCheck(model, input.randomised, decisions, options.target, scale,
                                         options.randomisation_max_decisions, rand_seed);
  }
  const std::vector<float> deletion_baseline = meanObservation(decisions, model.obsDim());
  r.deletion = deletionCurve(model, decisions, sal, deletion_baseline, options.deletion);
  r.permutation = permutationImportance(model, decisions, r.saliency.mean_abs, options.permutation);
  return r;
}

}  // namespace utm::xai
