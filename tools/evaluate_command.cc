// `utm evaluate [--episodes N] [--seed N] [--json]`: Table I beside the paper's figures
// (tools/experiments/table1.h).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/data_paths.h"
#include "tools/experiments/json_text.h"
#include "tools/experiments/robust_protocol.h"
#include "tools/experiments/table1.h"
#include "tools/progress.h"

namespace utm::tools {

namespace {

struct EvaluateOptions {
  experiments::Table1Config config;
  experiments::RobustConfig robust;
  std::string protocol = "paper";
  bool json = false;
  bool sampled = false;
};

nlohmann::ordered_json intervalJson(const experiments::RateInterval& r) { return {r.lo, r.hi}; }

int runRobust(EvaluateOptions& o) {
  experiments::RobustConfig& c = o.robust;
  if (c.adversaries.empty()) c.adversaries = experiments::robustPopulation(o.config.policy_dir);
  std::vector<experiments::RobustRow> rows;
  try {
    const auto modes = 1 + (c.sampled ? 1 : 0) + (c.reference ? 1 : 0) + (c.clairvoyant ? 1 : 0);
    const auto total = static_cast<long>((c.pursuit_leads.size() + c.adversaries.size()) * modes);
    ProgressBar bar(std::max(1L, total), "robust");
    rows = experiments::runRobustProtocol(c, [&](int done, int) { bar.update(done); });
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm evaluate: " << e.what() << "\n";
    return kExitFailure;
  }
  if (o.json) {
    nlohmann::ordered_json out;
    out["protocol"] = "robust";
    out["scenario"] = c.scenario;
    out["hero"] = c.hero;
    out["episodes_per_row"] = c.episodes;
    out["seed"] = c.seed;
    for (const experiments::RobustRow& r : rows) {
      out["robust"][r.key] = {{"label", r.label},
                              {"episodes", r.episodes},
                              {"goal_rate", r.goal.rate},
                              {"goal_ci95", intervalJson(r.goal)},
                              {"collision_rate", r.collision.rate},
                              {"collision_ci95", intervalJson(r.collision)},
                              {"timeout_rate", r.timeout.rate},
                              {"timeout_ci95", intervalJson(r.timeout)}};
    }
    std::cout << experiments::jsonText(out) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "Robust protocol: {} on {} ({} generated encounters per row, held-out seed {}; Wilson 95 % "
      "intervals)\n",
      c.hero, c.scenario, c.episodes, c.seed);
  std::cout << fmt::format("{:<44} {:>22} {:>22} {:>22}\n", "opponent", "goal", "collision",
                           "timeout");
  const auto cell = [](const experiments::RateInterval& r) {
    return fmt::format("{:5.1f}% [{:4.1f}, {:5.1f}]", 100 * r.rate, 100 * r.lo, 100 * r.hi);
  };
  for (const experiments::RobustRow& r : rows) {
    std::cout << fmt::format("{:<44} {:>22} {:>22} {:>22}\n", r.label, cell(r.goal),
                             cell(r.collision), cell(r.timeout));
  }
  return kExitOk;
}

std::string pct(double f) {
  return f < 0 ? std::string("    --") : fmt::format("{:5.1f}%", 100 * f);
}

void printJson(const experiments::Table1Config& c,
               const std::vector<experiments::Table1Row>& rows) {
  nlohmann::ordered_json out;
  out["episodes_per_setting"] = c.episodes;
  out["seed"] = c.seed;
  out["actions"] = c.greedy ? "greedy" : "sampled";
  for (const experiments::Table1Row& row : rows) {
    const experiments::Table1Setting& s = *row.setting;
    const policy::EpisodeStats& r = row.stats;
    nlohmann::ordered_json j;
    j["hero"] = s.hero;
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
    if (row.final_hero) {
      out["final_hero"][s.key] = j;
    } else {
      out[s.key] = j;
    }
  }
  std::cout << experiments::jsonText(out) << "\n";
}

void printTable(const experiments::Table1Config& c,
                const std::vector<experiments::Table1Row>& rows) {
  std::cout << fmt::format(
      "Table I: goal and collision rate across training phases ({} episodes each, seed {}, {} "
      "actions)\n",
      c.episodes, c.seed, c.greedy ? "greedy" : "sampled");
  std::cout << fmt::format("{:<32} {:>15} {:>15} {:>15}\n", "", "goal rate", "collision rate",
                           "timeouts");
  std::cout << fmt::format("{:<32} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}\n", "phase / scenario",
                           "ours", "paper", "ours", "paper", "ours", "paper");
  for (const experiments::Table1Row& row : rows) {
    const experiments::Table1Setting& s = *row.setting;
    const policy::EpisodeStats& r = row.stats;
    if (row.final_hero && &row == &rows[experiments::table1Settings().size()]) {
      std::cout << "The shipped final Hero (policy/hero_robust_shielded.ckpt, docs/robust.md) in "
                   "the same settings:\n";
    }
    std::cout << fmt::format("{:<32} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}\n", s.label,
                             pct(r.goalRate()), pct(s.paper_goal), pct(r.collisionRate()),
                             pct(s.paper_collision), pct(r.timeoutRate()), pct(s.paper_timeout));
  }
}

int runEvaluate(EvaluateOptions o) {
  if (o.protocol == "robust") return runRobust(o);
  if (o.protocol != "paper") {
    std::cerr << "utm evaluate: --protocol must be paper or robust (got '" << o.protocol << "')\n";
    return kExitBadInput;
  }
  o.config.greedy = !o.sampled;
  std::vector<experiments::Table1Row> rows;
  try {
    ProgressBar bar(static_cast<long>(experiments::table1Settings().size() +
                                      experiments::finalHeroSettings().size()),
                    "evaluate");
    rows = experiments::runTable1(o.config,
                                  [&](std::size_t done) { bar.update(static_cast<long>(done)); });
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm evaluate: " << e.what() << "\n";
    return kExitFailure;
  }
  if (o.json) {
    printJson(o.config, rows);
  } else {
    printTable(o.config, rows);
  }
  return kExitOk;
}

}  // namespace

void addEvaluateCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<EvaluateOptions>();
  experiments::Table1Config& c = o->config;
  // Shipped data by default (tools/data_paths.h); paths given as options keep their meaning.
  c.scenario_dir = shippedPath(c.scenario_dir);
  c.policy_dir = shippedPath(c.policy_dir);
  o->robust.hero = shippedPath(o->robust.hero);
  o->robust.scenario = shippedPath(o->robust.scenario);
  auto* cmd = app.add_subcommand(
      "evaluate",
      "Table I: goal/collision/timeout rates of the trained policies, beside the paper's");
  cmd->add_option("--protocol", o->protocol,
                  "paper: Table I on the paper's four settings; robust: generated encounters "
                  "against the robust curriculum's opponents, with Wilson intervals")
      ->capture_default_str();
  cmd->add_option("--episodes", c.episodes, "Episodes per setting (paper)")->capture_default_str();
  cmd->add_option("--encounters", o->robust.episodes, "Encounters per opponent (robust)")
      ->capture_default_str();
  cmd->add_option("--hero", o->robust.hero, "Hero checkpoint (robust)")->capture_default_str();
  cmd->add_option("--scenario", o->robust.scenario, "Generated-encounter file (robust)")
      ->capture_default_str();
  cmd->add_flag("!--no-reference", o->robust.reference,
                "Skip the reference evader's rows (robust)");
  cmd->add_flag("!--no-sampled", o->robust.sampled, "Skip the sampled Hero's rows (robust)");
  cmd->add_flag("--clairvoyant", o->robust.clairvoyant,
                "Add the clairvoyant planner's rows (robust; it simulates the opponents' real "
                "controllers: an upper reference, slow)");
  cmd->add_option("--adversary", o->robust.adversaries,
                  "Trained opponents (robust; default: <policy-dir>/robust/adversary_r*.ckpt)");
  cmd->add_option("--seed", c.seed, "Base seed (paper)")->capture_default_str();
  cmd->add_option("--robust-seed", o->robust.seed, "Base of the held-out seeds (robust)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json,
                "Print JSON (keys phase1, phase2, scenario1, scenario2; final_hero.scenario1/2)");
  cmd->add_flag("--sampled", o->sampled, "Sample actions from pi instead of the greedy argmax");
  cmd->add_option("--scenario-dir", c.scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", c.policy_dir, "Folder of the trained checkpoints")
      ->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = runEvaluate(*o); });
}

}  // namespace utm::tools
