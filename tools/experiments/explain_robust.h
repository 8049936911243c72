// XAI where it can fail (`utm explain --protocol robust`): Table III of a robust Hero on the
// robust protocol's generated encounters, beside a random-network control, with the
// randomisation check as a significance test and a positive control that must fail it.
//
// Data. The Hero (greedy) flies `protocol.episodes` generated encounters on the robust
// protocol's held-out seeds (encounter k on deriveSeed(protocol.seed, k)) against every opponent
// of the population (robust_protocol.h: scripted pursuit leads 0 / 0.5 / 1 s and the trained
// Adversaries), and every Hero decision is recorded with Decision::episode = k: an encounter is
// one data unit whatever the opponent, so the consistency halves split encounters, never the
// decisions of one encounter.
//
// Rows of Table III (saliency = |d chosen logit / d x| x the normaliser's input scale, the
// pipeline default of xai/saliency.h):
//  * hero: the trained checkpoint on its own decisions.
//  * random_control: the same architecture and normaliser with freshly initialised weights
//    (orthogonal, seed deriveSeed(xai_seed, 1)), explained on the SAME recorded states with its
//    own greedy action and distribution at each. Same states, so every difference between the
//    rows is the model's, not the data's (a control flying its own rollouts would crash early
//    and see other states, which confounds the two).
// Columns: consistency = split-half Spearman over `splits` random halves of the encounters
// (xai/split_half_consistency.h), mean and sd; decision transparency; confident ratio at 0.9;
// the randomisation p-value of the row's saliency (xai/model_dependence.h).
//
// Randomisation check: `draws` fully re-initialised copies of the Hero net (fresh orthogonal
// weights, seeds from deriveSeed(xai_seed, 2), the normaliser kept), attributed on a seeded
// sample of at most `max_decisions` decisions. Positive control: the data-only attribution of
// xai/data_attribution.h through the same test on the same sample and draws; it must fail.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "policy/episode_stats.h"
#include "tools/experiments/robust_protocol.h"
#include "xai/feature_info.h"
#include "xai/model_dependence.h"
#include "xai/split_half_consistency.h"

namespace utm::experiments {

/// The robust protocol's defaults with 200 encounters and the final Hero's network without its
/// shield, policy/hero_robust.ckpt (the `utm explain --protocol robust` default: the XAI explains
/// the network, and a shielded checkpoint would fly its shield's overrides as the decisions).
inline RobustConfig robustExplainProtocol() {
  RobustConfig p;
  p.episodes = 200;
  p.hero = "policy/hero_robust.ckpt";
  return p;
}

struct RobustExplainConfig {
  /// Scenario, Hero, opponents and held-out seed base of the robust protocol; `episodes` is the
  /// number of generated encounters (>= 2), each flown against every opponent. `sampled` and
  /// `reference` are ignored. Empty `adversaries`: the population of `policy_dir`.
  RobustConfig protocol = robustExplainProtocol();
  std::string policy_dir = "policy";  ///< where the default adversary population lives
  int draws = 20;                     ///< random networks of the randomisation check, 1..1000
  int splits = 100;                   ///< random halves of the encounters, >= 1
  int max_decisions = 5000;           ///< decisions sampled for the randomisation check, >= 1
  std::uint64_t xai_seed = 1;         ///< seed of the random networks, splits and sampling
  xai::ModelDependenceOptions test;   ///< threshold tau and alpha of the randomisation check
  double confidence_threshold = 0.9;  ///< of the confident ratio, in (0, 1]
};

/// One row of Table III.
struct RobustTable3Row {
  std::string key;                        ///< "hero" or "random_control"
  std::vector<double> mean_saliency;      ///< per feature, over all decisions
  xai::SplitHalfConsistency consistency;  ///< split-half over encounters
  double transparency = 0.0;              ///< in [0, 1]
  double confident_ratio = 0.0;           ///< fraction of decisions with max pi >= threshold
  xai::ModelDependenceTest randomisation;
};

struct RobustExplainResult {
  RobustExplainConfig config;  ///< as run (adversaries filled in)
  std::vector<RobustOpponent> opponents;
  std::vector<policy::EpisodeStats> outcomes;  ///< per opponent, same order
  int decisions = 0;                           ///< recorded Hero decisions
  std::vector<xai::FeatureInfo> features;
  RobustTable3Row hero, random_control;
  xai::ModelDependenceTest positive_control;  ///< the data-only attribution's test
  /// The test of saliency scaled by the feature std over the decisions (saliency.h's
  /// kFeatureStd), an attribution part model, part data.
  xai::ModelDependenceTest feature_std_saliency;
  double hero_control_spearman = 0.0;  ///< of the two rows' mean saliency
};

/// Flies the episodes and runs every analysis. `on_episode(started, total)` before each episode.
/// Throws std::invalid_argument for a config outside the ranges above, scenario::ScenarioError
/// for a bad scenario and std::runtime_error for a missing or unreadable checkpoint.
RobustExplainResult runRobustExplain(const RobustExplainConfig& config,
                                     const std::function<void(int, int)>& on_episode = {});

/// Every figure under "robust": protocol, outcomes, table3.{hero,random_control}.*,
/// randomisation.*, positive_control.*, saliency (see docs/xai.md).
nlohmann::ordered_json robustExplainJson(const RobustExplainResult& result);

/// Table III rows and the verdicts as printable text.
std::string robustExplainText(const RobustExplainResult& result);

/// Writes `dir`/metrics.json (robustExplainJson), table3.csv, randomisation.csv,
/// consistency_splits.csv, saliency.csv and outcomes.csv (dir is created). Throws
/// std::runtime_error if a file cannot be written.
void writeRobustExplain(const RobustExplainResult& result, const std::string& dir);

}  // namespace utm::experiments
