#include "tools/experiments/explain_robust.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "tools/experiments/decision_recorder.h"
#include "tools/experiments/json_text.h"
#include "utm/rng.h"
#include "xai/csv.h"
#include "xai/data_attribution.h"
#include "xai/entropy_metrics.h"
#include "xai/mlp_policy_model.h"
#include "xai/saliency.h"
#include "xai/sampling.h"
#include "xai/stats.h"

namespace utm::experiments {
namespace {

/// Seed streams derived from RobustExplainConfig::xai_seed.
constexpr std::uint64_t kControlStream = 1;
constexpr std::uint64_t kDrawStream = 2;
constexpr std::uint64_t kSplitStream = 3;
constexpr std::uint64_t kSampleStream = 4;

void validate(const RobustExplainConfig& c) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("explain --protocol robust: " + what);
  };
  if (c.protocol.episodes < 2) bad(fmt::format("{} encounters (>= 2)", c.protocol.episodes));
  if (c.draws < 1 || c.draws > 1000) bad(fmt::format("{} draws (1..1000)", c.draws));
  if (c.splits < 1) bad(fmt::format("{} splits (>= 1)", c.splits));
  if (c.max_decisions < 1) bad(fmt::format("max decisions {} (>= 1)", c.max_decisions));
  if (!(c.confidence_threshold > 0.0 && c.confidence_threshold <= 1.0)) {
    bad(fmt::format("confidence threshold {}", c.confidence_threshold));
  }
}

/// The pipeline's saliency: |d chosen logit / d x| times the model's input scale.
xai::AttributionMatrix scaledSaliency(const xai::PolicyModel& model,
                                      std::span<const xai::Decision> decisions) {
  xai::AttributionMatrix m =
      xai::saliencyMatrix(model, decisions, xai::AttributionTarget::kChosenLogit);
  xai::scaleColumns(m, model.inputScale());
  return m;
}

/// The kFeatureStd variant: |d chosen logit / d x_j| x sigma_j (std of feature j over the
/// decisions); sigma_j / s_j is shared by every network behind the normaliser.
xai::AttributionMatrix featureStdSaliency(const xai::PolicyModel& model,
                                          std::span<const xai::Decision> decisions) {
  xai::AttributionMatrix m =
      xai::saliencyMatrix(model, decisions, xai::AttributionTarget::kChosenLogit);
  xai::scaleColumns(m, xai::featureStd(decisions, model.obsDim()));
  return m;
}

xai::AttributionMatrix dataOnly(const xai::PolicyModel& model,
                                std::span<const xai::Decision> decisions) {
  return xai::dataDeviationAttribution(decisions, model.obsDim());
}

/// The decisions with `model`'s own greedy action and distribution at each recorded state.
std::vector<xai::Decision> decisionsOf(const xai::PolicyModel& model,
                                       const std::vector<xai::Decision>& recorded) {
  std::vector<xai::Decision> out = recorded;
  for (xai::Decision& d : out) {
    d.probs = xai::actionProbabilities(model, d.obs);
    d.action = xai::argmax(d.probs);
  }
  return out;
}

RobustTable3Row table3Row(std::string key, const xai::PolicyModel& model,
                          const std::vector<xai::Decision>& decisions,
                          std::span<const xai::PolicyModel* const> draws,
                          std::span<const int> sample, const RobustExplainConfig& c) {
  RobustTable3Row row;
  row.key = std::move(key);
  const xai::AttributionMatrix s = scaledSaliency(model, decisions);
  row.mean_saliency = s.columnMeans();
  std::vector<int> groups;
  groups.reserve(decisions.size());
  for (const xai::Decision& d : decisions) groups.push_back(d.episode);
  row.consistency =
      xai::splitHalfConsistency(s, groups, c.splits, deriveSeed(c.xai_seed, kSplitStream));
  row.transparency = xai::decisionTransparency(decisions, model.numActions());
  row.confident_ratio = xai::confidentRatio(decisions, c.confidence_threshold);
  std::vector<xai::Decision> sampled;
  for (const int i : sample) sampled.push_back(decisions[i]);
  row.randomisation = xai::modelDependenceTest(scaledSaliency, model, draws, sampled, c.test);
  return row;
}

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json testJson(const xai::ModelDependenceTest& t) {
  nlohmann::ordered_json j;
  j["p_value"] = number(t.p_value);
  j["pass"] = t.pass;
  j["threshold"] = t.threshold;
  j["alpha"] = t.alpha;
  j["draws"] = t.draws;
  j["decisions"] = t.decisions;
  j["agreeing_draws"] = t.agreeing;
  j["similarity_mean"] = number(t.similarity_mean);
  j["similarity_max"] = number(t.similarity_max);
  j["random_pairs_mean"] = number(t.random_pairs.mean);
  j["random_pairs_sd"] = number(t.random_pairs.std);
  nlohmann::ordered_json sims = nlohmann::ordered_json::array();
  for (const double s : t.similarity) sims.push_back(number(s));
  j["similarity"] = sims;
  return j;
}

nlohmann::ordered_json rowJson(const RobustTable3Row& r) {
  nlohmann::ordered_json j;
  j["consistency_rho"] = number(r.consistency.mean);
  j["consistency_sd"] = number(r.consistency.std);
  j["consistency_splits"] = static_cast<int>(r.consistency.spearman.size());
  j["transparency"] = number(r.transparency);
  j["confident_ratio"] = number(r.confident_ratio);
  j["randomisation_p_value"] = number(r.randomisation.p_value);
  j["randomisation_pass"] = r.randomisation.pass;
  j["randomisation_similarity_mean"] = number(r.randomisation.similarity_mean);
  return j;
}

std::string verdict(bool pass) { return pass ? "pass" : "FAIL"; }

}  // namespace

RobustExplainResult runRobustExplain(const RobustExplainConfig& config,
                                     const std::function<void(int, int)>& on_episode) {
  validate(config);
  RobustExplainResult r;
  r.config = config;
  RobustConfig& protocol = r.config.protocol;
  if (protocol.adversaries.empty()) protocol.adversaries = robustPopulation(config.policy_dir);
  r.opponents = robustOpponents(protocol);
  const policy::Checkpoint hero_ck = policy::loadCheckpoint(protocol.hero);

  // 1. The Hero's decisions on every (encounter, opponent) episode.
  std::vector<xai::Decision> decisions;
  DecisionRecorder recorder(hero_ck, /*greedy=*/true, decisions);
  const int total = static_cast<int>(r.opponents.size()) * protocol.episodes;
  int done = 0;
  for (const RobustOpponent& o : r.opponents) {
    training::EvalSpec spec = robustEvalSpec(protocol, o, /*greedy=*/true);
    spec.hero_controller = &recorder;
    spec.on_episode = [&](int k) {
      recorder.setEpisode(k);
      if (on_episode) on_episode(++done, total);
    };
    r.outcomes.push_back(training::evaluate(spec));
  }
  r.decisions = static_cast<int>(decisions.size());
  if (r.decisions < 1) throw std::invalid_argument("explain --protocol robust: no decisions");

  // 2. The models: trained Hero, the control, the randomisation draws.
  const xai::MlpPolicyModel hero(hero_ck);
  r.features = xai::checkpointFeatures(hero_ck);
  const xai::MlpPolicyModel control =
      xai::fullRandomisations(hero, deriveSeed(config.xai_seed, kControlStream), 1)[0].model;
  const std::vector<xai::RandomisedMlp> draws =
      xai::fullRandomisations(hero, deriveSeed(config.xai_seed, kDrawStream), config.draws);
  std::vector<const xai::PolicyModel*> draw_models;
  for (const xai::RandomisedMlp& d : draws) draw_models.push_back(&d.model);
  const std::vector<int> sample = xai::sampleIndices(r.decisions, config.max_decisions,
                                                     deriveSeed(config.xai_seed, kSampleStream));

  // 3. Table III rows, the randomisation checks and the positive control.
  std::vector<xai::Decision> hero_decisions = decisions;  // the actions as flown
  xai::fillProbabilities(hero, hero_decisions);
  r.hero = table3Row("hero", hero, hero_decisions, draw_models, sample, r.config);
  r.random_control = table3Row("random_control", control, decisionsOf(control, decisions),
                               draw_models, sample, r.config);
  std::vector<xai::Decision> sampled;
  for (const int i : sample) sampled.push_back(hero_decisions[i]);
  r.positive_control = xai::modelDependenceTest(dataOnly, hero, draw_models, sampled, config.test);
  r.feature_std_saliency =
      xai::modelDependenceTest(featureStdSaliency, hero, draw_models, sampled, config.test);
  r.hero_control_spearman = xai::spearman(r.hero.mean_saliency, r.random_control.mean_saliency);
  return r;
}

nlohmann::ordered_json robustExplainJson(const RobustExplainResult& r) {
  const RobustConfig& p = r.config.protocol;
  nlohmann::ordered_json robust;
  nlohmann::ordered_json proto;
  proto["scenario"] = p.scenario;
  proto["hero"] = p.hero;
  nlohmann::ordered_json opp = nlohmann::ordered_json::array();
  for (const RobustOpponent& o : r.opponents) opp.push_back(o.key);
  proto["opponents"] = opp;
  proto["encounters"] = p.episodes;
  proto["episodes"] = p.episodes * static_cast<int>(r.opponents.size());
  proto["decisions"] = r.decisions;
  proto["heldout_seed"] = p.seed;
  proto["xai_seed"] = r.config.xai_seed;
  proto["draws"] = r.config.draws;
  proto["splits"] = r.config.splits;
  proto["max_decisions"] = r.config.max_decisions;
  proto["confidence_threshold"] = r.config.confidence_threshold;
  robust["protocol"] = proto;
  nlohmann::ordered_json outcomes;
  for (std::size_t i = 0; i < r.opponents.size(); ++i) {
    const policy::EpisodeStats& s = r.outcomes[i];
    const double n = std::max(1, s.episodes);
    outcomes[r.opponents[i].key] = {{"episodes", s.episodes},
                                    {"goal_rate", s.goals / n},
                                    {"collision_rate", s.collisions / n},
                                    {"timeout_rate", s.timeouts / n}};
  }
  robust["outcomes"] = outcomes;
  robust["table3"]["hero"] = rowJson(r.hero);
  robust["table3"]["random_control"] = rowJson(r.random_control);
  robust["table3"]["hero_control_saliency_spearman"] = number(r.hero_control_spearman);
  robust["randomisation"] = testJson(r.hero.randomisation);
  robust["random_control_randomisation"] = testJson(r.random_control.randomisation);
  robust["positive_control"] = testJson(r.positive_control);
  robust["positive_control"]["fails_as_required"] = !r.positive_control.pass;
  robust["feature_std_saliency"] = testJson(r.feature_std_saliency);
  nlohmann::ordered_json top = nlohmann::ordered_json::array();
  for (const int j : xai::descendingOrder(r.hero.mean_saliency)) {
    if (top.size() == 10) break;
    top.push_back(r.features[j].name);
  }
  robust["saliency_top10"] = top;
  nlohmann::ordered_json out;
  out["robust"] = robust;
  return out;
}

std::string robustExplainText(const RobustExplainResult& r) {
  std::string s = fmt::format(
      "Table III, robust protocol: {} on {} generated encounters x {} opponents ({} decisions)\n",
      r.config.protocol.hero, r.config.protocol.episodes, r.opponents.size(), r.decisions);
  s += fmt::format("{:<16} {:>22} {:>13} {:>16} {:>18}\n", "row", "consistency rho (sd)",
                   "transparency", "confident ratio", "randomisation p");
  for (const RobustTable3Row* row : {&r.hero, &r.random_control}) {
    s += fmt::format("{:<16} {:>14.4f} ({:.4f}) {:>13.3f} {:>15.1f}% {:>11.2g} {:>6}\n", row->key,
                     row->consistency.mean, row->consistency.std, row->transparency,
                     100.0 * row->confident_ratio, row->randomisation.p_value,
                     verdict(row->randomisation.pass));
  }
  const xai::ModelDependenceTest& h = r.hero.randomisation;
  s += fmt::format(
      "randomisation check (saliency, {} draws, tau {:g}): {} of {} draws with rho >= tau, "
      "mean rho {:.3f} (random vs random {:.3f} +- {:.3f}), p = {:.3g}: {}\n",
      h.draws, h.threshold, h.agreeing, h.draws, h.similarity_mean, h.random_pairs.mean,
      h.random_pairs.std, h.p_value, verdict(h.pass));
  const xai::ModelDependenceTest& pc = r.positive_control;
  s += fmt::format(
      "positive control (data-only attribution): {} of {} draws with rho >= tau, mean rho "
      "{:.3f}, p = {:.3g}: {} ({})\n",
      pc.agreeing, pc.draws, pc.similarity_mean, pc.p_value, verdict(pc.pass),
      pc.pass ? "the check is NOT fit for purpose" : "fails as required");
  return s;
}

void writeRobustExplain(const RobustExplainResult& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/metrics.json");
    if (!f) throw std::runtime_error("cannot write " + dir + "/metrics.json");
    f << jsonText(robustExplainJson(r)) << "\n";
  }
  xai::CsvWriter t3(dir + "/table3.csv",
                    "row,consistency_rho,consistency_sd,transparency,confident_ratio,"
                    "randomisation_p_value,randomisation_pass");
  for (const RobustTable3Row* row : {&r.hero, &r.random_control}) {
    t3.row(row->key, row->consistency.mean, row->consistency.std, row->transparency,
           row->confident_ratio, row->randomisation.p_value, row->randomisation.pass ? 1 : 0);
  }
  t3.close();
  xai::CsvWriter rnd(dir + "/randomisation.csv",
                     "draw,hero_spearman,random_control_spearman,positive_control_spearman,"
                     "feature_std_spearman");
  for (int k = 0; k < r.hero.randomisation.draws; ++k) {
    rnd.row(k + 1, r.hero.randomisation.similarity[k], r.random_control.randomisation.similarity[k],
            r.positive_control.similarity[k], r.feature_std_saliency.similarity[k]);
  }
  rnd.close();
  xai::CsvWriter sp(dir + "/consistency_splits.csv", "split,hero_spearman,random_control_spearman");
  for (std::size_t k = 0; k < r.hero.consistency.spearman.size(); ++k) {
    sp.row(static_cast<int>(k), r.hero.consistency.spearman[k],
           r.random_control.consistency.spearman[k]);
  }
  sp.close();
  xai::CsvWriter sal(dir + "/saliency.csv",
                     "feature,group,hero_mean_saliency,hero_rank,random_control_mean_saliency,"
                     "positive_control_mean");
  const std::vector<int> order = xai::descendingOrder(r.hero.mean_saliency);
  std::vector<int> rank(order.size());
  for (std::size_t p = 0; p < order.size(); ++p) rank[order[p]] = static_cast<int>(p) + 1;
  for (std::size_t j = 0; j < r.features.size(); ++j) {
    sal.row(r.features[j].name, r.features[j].group, r.hero.mean_saliency[j], rank[j],
            r.random_control.mean_saliency[j], r.positive_control.trained_mean[j]);
  }
  sal.close();
  xai::CsvWriter out(dir + "/outcomes.csv",
                     "opponent,episodes,goal_rate,collision_rate,timeout_rate");
  for (std::size_t i = 0; i < r.opponents.size(); ++i) {
    const policy::EpisodeStats& s = r.outcomes[i];
    const double n = std::max(1, s.episodes);
    out.row(r.opponents[i].key, s.episodes, s.goals / n, s.collisions / n, s.timeouts / n);
  }
  out.close();
}

}  // namespace utm::experiments
