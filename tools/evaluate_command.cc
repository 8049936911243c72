#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/progress.h"
#include "training/evaluation.h"

namespace utm::tools {

namespace {

struct EvaluateOptions {
  int episodes = 200;
  std::uint64_t seed = 1;
  bool json = false;
  bool sampled = false;
  std::string scenario_dir = "scenarios/stock";
  std::string policy_dir = "policy";
};

/// One row of Table I with the paper's figures.
struct Setting {
  const char* key;
  const char* label;
  const char* scenario;
  const char* hero;
  const char* adversary;
  double paper_goal, paper_collision, paper_timeout;  // fractions; < 0: not reported
};

constexpr Setting kSettings[] = {
    {"phase1", "Phase 1 (Hero + Friend)", "phase1", "hero_phase1", "", 0.971, -1, 0.029},
    {"phase2", "Phase 2 (Adversary vs. Hero)", "phase2", "hero_phase1", "adversary_phase2", 0.246,
     0.754, 0.0},
    {"scenario1", "Scenario 1 (Single attack)", "scenario1", "hero_scenario1", "adversary_phase2",
     0.906, 0.094, 0.0},
    {"scenario2", "Scenario 2 (Persistent attacks)", "scenario2", "hero_scenario2",
     "adversary_phase2", 0.866, 0.134, 0.0},
};

std::string pct(double f) {
  return f < 0 ? std::string("    --") : fmt::format("{:5.1f}%", 100 * f);
}

int runEvaluate(const EvaluateOptions& o) {
  nlohmann::ordered_json out;
  out["episodes_per_setting"] = o.episodes;
  out["seed"] = o.seed;
  out["actions"] = o.sampled ? "sampled" : "greedy";
  std::vector<policy::EpisodeStats> results;
  ProgressBar bar(4, "evaluate");
  for (const Setting& s : kSettings) {
    training::EvalSpec spec;
    spec.scenario_file = fmt::format("{}/{}.pbtxt", o.scenario_dir, s.scenario);
    spec.hero_checkpoint = fmt::format("{}/{}.ckpt", o.policy_dir, s.hero);
    if (*s.adversary)
      spec.adversary_checkpoint = fmt::format("{}/{}.ckpt", o.policy_dir, s.adversary);
    spec.episodes = o.episodes;
    spec.seed = o.seed;
    spec.greedy = !o.sampled;
    try {
      results.push_back(training::evaluate(spec));
    } catch (const scenario::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "utm evaluate: " << s.key << ": " << e.what() << "\n";
      return kExitFailure;
    }
    const policy::EpisodeStats& r = results.back();
    nlohmann::ordered_json j;
    j["episodes"] = r.episodes;
    j["goal_rate"] = r.goalRate();
    j["collision_rate"] = r.collisionRate();
    j["timeout_rate"] = r.timeoutRate();
    j["evasion_rate"] = r.evasionRate();
    j["mean_steps"] = r.meanSteps();
    j["min_separation_adversary_m"] =
        std::isfinite(r.min_sep_adversary) ? nlohmann::ordered_json(r.min_sep_adversary) : nullptr;
    j["paper"] = {
        {"goal_rate", s.paper_goal},
        {"collision_rate", s.paper_collision < 0 ? nlohmann::ordered_json(nullptr)
                                                 : nlohmann::ordered_json(s.paper_collision)},
        {"timeout_rate", s.paper_timeout}};
    out[s.key] = j;
    bar.update(static_cast<long>(results.size()));
  }
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "Table I: goal and collision rate across training phases ({} episodes each, seed {}, {} "
      "actions)\n",
      o.episodes, o.seed, o.sampled ? "sampled" : "greedy");
  std::cout << fmt::format("{:<32} {:>15} {:>15} {:>15}\n", "", "goal rate", "collision rate",
                           "timeouts");
  std::cout << fmt::format("{:<32} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}\n", "phase / scenario",
                           "ours", "paper", "ours", "paper", "ours", "paper");
  for (size_t i = 0; i < results.size(); ++i) {
    const Setting& s = kSettings[i];
    const policy::EpisodeStats& r = results[i];
    std::cout << fmt::format("{:<32} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}\n", s.label,
                             pct(r.goalRate()), pct(s.paper_goal), pct(r.collisionRate()),
                             pct(s.paper_collision), pct(r.timeoutRate()), pct(s.paper_timeout));
  }
  return kExitOk;
}

}  // namespace

void addEvaluateCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<EvaluateOptions>();
  auto* cmd = app.add_subcommand(
      "evaluate",
      "Table I: goal/collision/timeout rates of the trained policies, beside the paper's");
  cmd->add_option("--episodes", o->episodes, "Episodes per setting")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Base seed")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON (keys phase1, phase2, scenario1, scenario2)");
  cmd->add_flag("--sampled", o->sampled, "Sample actions from pi instead of the greedy argmax");
  cmd->add_option("--scenario-dir", o->scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", o->policy_dir, "Folder of the trained checkpoints")
      ->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = runEvaluate(*o); });
}

}  // namespace utm::tools
