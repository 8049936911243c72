// Table I driver (`utm evaluate`): goal, collision and timeout rates of the trained policies on
// the paper's four settings (Phase 1, Phase 2, Scenario 1, Scenario 2), each evaluated by
// training::evaluate on its stock scenario, beside the paper's figures. The four rows fly the
// policies of the paper's curriculum (policy/paper/ holds its Phase 3 Heroes); two more rows fly
// the shipped final Hero (policy/hero_robust_shielded.ckpt: the robust curriculum's network with
// its predictive shield, docs/robust.md) in the Scenario 1 and 2 settings against the same Phase 2
// Adversary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "policy/episode_stats.h"

namespace utm::experiments {

/// One row of Table I: which files it flies and the paper's figures.
struct Table1Setting {
  const char* key;        ///< JSON key: "phase1", "phase2", "scenario1", "scenario2"
  const char* label;      ///< row label of the printed table
  const char* scenario;   ///< stock scenario file stem (<scenario_dir>/<scenario>.pbtxt)
  const char* hero;       ///< Hero (and Friend) checkpoint stem (<policy_dir>/<hero>.ckpt)
  const char* adversary;  ///< Adversary checkpoint stem; "" = the scenario's own controller
  /// The paper's rates, fractions in [0, 1]; < 0 where the paper does not report one.
  double paper_goal, paper_collision, paper_timeout;
};

/// The four settings in table order.
std::span<const Table1Setting> table1Settings();

/// The final Hero's rows: Scenario 1 and 2 with Hero and Friend on
/// policy/hero_robust_shielded.ckpt.
std::span<const Table1Setting> finalHeroSettings();

struct Table1Config {
  int episodes = 200;      ///< episodes per setting, >= 1
  std::uint64_t seed = 1;  ///< base seed: episode k of every setting uses deriveSeed(seed, k)
  bool greedy = true;      ///< argmax actions (false: sampled from pi)
  std::string scenario_dir = "scenarios/stock";  ///< folder of the stock scenarios
  std::string policy_dir = "policy";             ///< folder of the trained checkpoints
  bool final_hero = true;  ///< also evaluate finalHeroSettings() after the four rows
};

/// One evaluated row.
struct Table1Row {
  const Table1Setting* setting = nullptr;  ///< into table1Settings() or finalHeroSettings()
  bool final_hero = false;                 ///< a row of finalHeroSettings()
  policy::EpisodeStats stats;              ///< outcomes of config.episodes episodes
};

/// Evaluates every setting in table order, then the final Hero's rows (config.final_hero);
/// `on_row` is called with the number of rows done (1..4, or 1..6) after each. Throws
/// scenario::ScenarioError for a bad scenario file and std::runtime_error "<key>: <reason>" for any
/// other failure of a setting (missing checkpoint, episodes < 1).
std::vector<Table1Row> runTable1(const Table1Config& config,
                                 const std::function<void(std::size_t)>& on_row = {});

}  // namespace utm::experiments
