#include "tools/experiments/table1.h"

#include <fmt/format.h>

#include <stdexcept>

#include "scenarios/scenario_error.h"
#include "training/evaluation.h"

namespace utm::experiments {

std::span<const Table1Setting> table1Settings() {
  static constexpr Table1Setting kSettings[] = {
      {"phase1", "Phase 1 (Hero + Friend)", "phase1", "hero_phase1", "", 0.971, -1, 0.029},
      {"phase2", "Phase 2 (Adversary vs. Hero)", "phase2", "hero_phase1", "adversary_phase2", 0.246,
       0.754, 0.0},
      {"scenario1", "Scenario 1 (Single attack)", "scenario1", "paper/hero_scenario1",
       "adversary_phase2", 0.906, 0.094, 0.0},
      {"scenario2", "Scenario 2 (Persistent attacks)", "scenario2", "paper/hero_scenario2",
       "adversary_phase2", 0.866, 0.134, 0.0},
  };
  return kSettings;
}

std::span<const Table1Setting> finalHeroSettings() {
  static constexpr Table1Setting kSettings[] = {
      {"scenario1", "Scenario 1, final Hero", "scenario1", "hero_robust_shielded",
       "adversary_phase2", 0.906, 0.094, 0.0},
      {"scenario2", "Scenario 2, final Hero", "scenario2", "hero_robust_shielded",
       "adversary_phase2", 0.866, 0.134, 0.0},
  };
  return kSettings;
}

std::vector<Table1Row> runTable1(const Table1Config& config,
                                 const std::function<void(std::size_t)>& on_row) {
  std::vector<const Table1Setting*> settings;
  for (const Table1Setting& s : table1Settings()) settings.push_back(&s);
  if (config.final_hero) {
    for (const Table1Setting& s : finalHeroSettings()) settings.push_back(&s);
  }
  std::vector<Table1Row> rows;
  for (const Table1Setting* setting : settings) {
    const Table1Setting& s = *setting;
    const bool final_hero = rows.size() >= table1Settings().size();
    training::EvalSpec spec;
    spec.scenario_file = fmt::format("{}/{}.pbtxt", config.scenario_dir, s.scenario);
    spec.hero_checkpoint = fmt::format("{}/{}.ckpt", config.policy_dir, s.hero);
    if (*s.adversary) {
      spec.adversary_checkpoint = fmt::format("{}/{}.ckpt", config.policy_dir, s.adversary);
    }
    spec.episodes = config.episodes;
    spec.seed = config.seed;
    spec.greedy = config.greedy;
    try {
      rows.push_back({&s, final_hero, training::evaluate(spec)});
    } catch (const scenario::ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(
          fmt::format("{}{}: {}", final_hero ? "final_hero." : "", s.key, e.what()));
    }
    if (on_row) on_row(rows.size());
  }
  return rows;
}

}  // namespace utm::experiments
