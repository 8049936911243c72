// The robust evaluation protocol (`utm evaluate --protocol robust`): a Hero on generated
// encounters (scenarios/stock/robust.pbtxt by default) against every opponent of the robust
// curriculum's population — the scripted pursuers and each round's trained Adversary — on
// held-out seeds (the evaluation seed stream is disjoint from training's), greedy and sampled,
// every rate with its Wilson 95 % interval. The pooled row sums all opponents.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "policy/episode_stats.h"
#include "tools/experiments/wilson.h"
#include "training/evaluation.h"

namespace utm::experiments {

struct RobustConfig {
  std::string scenario = "scenarios/stock/robust.pbtxt";  ///< a file with `encounters`
  /// Flies Hero and Friend; default: the shipped final Hero (network + predictive shield).
  std::string hero = "policy/hero_robust_shielded.ckpt";
  std::vector<std::string>
      adversaries;  ///< trained opponents (default: policy/robust/adversary_r*)
  std::vector<double> pursuit_leads = {0.0, 0.5, 1.0};  ///< scripted opponents [s]
  int episodes = 1000;                                  ///< encounters per opponent, >= 1
  std::uint64_t seed = 7'000'001;  ///< base of the held-out seeds (deriveSeed(seed, k))
  bool sampled = true;             ///< also run with sampled Hero actions
  bool reference = true;           ///< also fly the reference evader as the Hero (its own rows)
  /// Also fly the clairvoyant planner (policy/clairvoyant_planner.h) as the Hero, greedy
  /// opponents (its own rows; slow: about 1,000x the policy's cost per decision in a threat).
  bool clairvoyant = false;
};

/// Rates of one row with their intervals.
struct RobustRow {
  std::string key;    ///< JSON key, e.g. "pursuit_0.5s", "adversary_r2_sampled", "pooled"
  std::string label;  ///< printed label
  long episodes = 0;
  RateInterval goal, collision, timeout;
};

/// One opponent of the population: a scripted pursuer or a trained Adversary.
struct RobustOpponent {
  std::string key;         ///< JSON key stem, e.g. "pursuit_0.5s", "adversary_r2"
  std::string label;       ///< printed label
  std::string checkpoint;  ///< trained Adversary ("" = scripted pursuit)
  double lead_s = 0.0;     ///< pursuit lead time [s] (scripted only)
};

/// The opponents of `config`: one scripted pursuer per lead, then each trained Adversary.
std::vector<RobustOpponent> robustOpponents(const RobustConfig& config);

/// The evaluation of `config`'s Hero against `opponent` on the held-out encounters
/// (config.episodes of them, episode k on seed deriveSeed(config.seed, k)), greedy or sampled.
training::EvalSpec robustEvalSpec(const RobustConfig& config, const RobustOpponent& opponent,
                                  bool greedy);

/// The trained adversaries of `policy_dir`/robust (adversary_r1.ckpt, r2, ... while present).
std::vector<std::string> robustPopulation(const std::string& policy_dir);

/// Runs every (opponent, action mode) row, the reference evader's rows (key
/// "reference_<opponent>"), the clairvoyant planner's ("clairvoyant_<opponent>"), then the
/// pooled rows. `on_row(done, total)`.
std::vector<RobustRow> runRobustProtocol(const RobustConfig& config,
                                         const std::function<void(int, int)>& on_row = {});

/// The row of `stats` (rates and intervals).
RobustRow robustRow(std::string key, std::string label, const policy::EpisodeStats& stats);

}  // namespace utm::experiments
