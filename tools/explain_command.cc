// `utm explain --scenario {1,2} [--episodes N] --out DIR [--json]`: the XAI report of a Phase 3
// Hero policy (tools/experiments/explain_run.h), written by xai/report_writer.h.
// `utm explain --protocol robust [--hero CKPT] [--encounters N] [--draws N] [--out DIR] [--json]`:
// Table III of a robust Hero on generated encounters with a random-network control, the
// randomisation p-value and the positive control (tools/experiments/explain_robust.h).
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/data_paths.h"
#include "tools/experiments/explain_robust.h"
#include "tools/experiments/explain_run.h"
#include "tools/experiments/json_text.h"
#include "tools/progress.h"
#include "xai/report_writer.h"

namespace utm::tools {

namespace {

struct ExplainCliOptions {
  std::string protocol = "paper";
  experiments::ExplainRunConfig config;
  experiments::RobustExplainConfig robust;
  std::string out;
  bool scenario_given = false;
  bool json = false;
  bool no_plots = false;
};

int runRobustExplain(const ExplainCliOptions& o) {
  experiments::RobustExplainConfig c = o.robust;
  c.xai_seed = o.config.seed;
  c.policy_dir = o.config.policy_dir;
  experiments::RobustExplainResult r;
  try {
    std::unique_ptr<ProgressBar> bar;
    r = experiments::runRobustExplain(c, [&](int done, int total) {
      if (!bar) bar = std::make_unique<ProgressBar>(total, "explain: episodes");
      bar->update(done);
    });
    if (!o.out.empty()) experiments::writeRobustExplain(r, o.out);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "utm explain: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm explain: " << e.what() << "\n";
    return kExitFailure;
  }
  if (o.json) {
    std::cout << experiments::jsonText(experiments::robustExplainJson(r)) << "\n";
  } else {
    std::cout << experiments::robustExplainText(r);
    if (!o.out.empty()) std::cout << "report: " << o.out << "/metrics.json\n";
  }
  return kExitOk;
}

int runExplain(const ExplainCliOptions& o) {
  if (o.protocol == "robust") return runRobustExplain(o);
  if (o.protocol != "paper") {
    std::cerr << "utm explain: --protocol must be paper or robust (got '" << o.protocol << "')\n";
    return kExitBadInput;
  }
  const experiments::ExplainRunConfig& c = o.config;
  if (!o.scenario_given || o.out.empty()) {
    std::cerr << "utm explain: --scenario and --out are required with the paper protocol\n";
    return kExitBadInput;
  }
  if (c.scenario != 1 && c.scenario != 2) {
    std::cerr << "utm explain: --scenario must be 1 or 2\n";
    return kExitBadInput;
  }
  if (c.episodes < 5) {
    std::cerr << "utm explain: --episodes must be >= 5 (five consistency splits)\n";
    return kExitBadInput;
  }
  xai::ExplainReport rep;
  try {
    ProgressBar bar(c.episodes, "explain: episodes");
    rep = experiments::runExplain(c, [&](int done) { bar.update(done); });
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm explain: " << e.what() << "\n";
    return kExitFailure;
  }
  try {
    std::filesystem::create_directories(o.out);
    const std::string script = o.no_plots ? "" : shippedPath("tools/plot_xai.py");
    const int plot_status = xai::writeReport(rep, o.out, script);
    if (plot_status != 0) {
      std::cerr << "utm explain: the plot script failed (status " << plot_status << "), see "
                << o.out << "/plot_xai.log\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "utm explain: " << e.what() << "\n";
    return kExitFailure;
  }
  if (o.json) {
    std::cout << experiments::jsonText(xai::summaryJson(rep)) << "\n";
  } else {
    std::cout << xai::tableThreeText({&rep});
    std::cout << "report: " << o.out << "/report.html\n";
  }
  return kExitOk;
}

}  // namespace

void addExplainCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ExplainCliOptions>();
  experiments::ExplainRunConfig& c = o->config;
  // Shipped data by default (tools/data_paths.h); paths given as options keep their meaning.
  c.scenario_dir = shippedPath(c.scenario_dir);
  c.policy_dir = shippedPath(c.policy_dir);
  o->robust.protocol.hero = shippedPath(o->robust.protocol.hero);
  o->robust.protocol.scenario = shippedPath(o->robust.protocol.scenario);
  auto* cmd = app.add_subcommand(
      "explain",
      "Explain a Phase 3 Hero policy: the paper's ten XAI methods, Table III, sanity checks, "
      "figures and report.html");
  cmd->add_option("--protocol", o->protocol,
                  "paper (a stock scenario, --scenario) or robust (generated encounters)")
      ->capture_default_str();
  auto* scenario =
      cmd->add_option("--scenario", c.scenario, "Phase 3 scenario of the paper protocol: 1 or 2");
  cmd->add_option("--episodes", c.episodes, "Evaluation episodes")->capture_default_str();
  cmd->add_option("--seed", c.seed,
                  "Seed of the episodes and of the XAI sampling (robust: of the random networks, "
                  "splits and sampling; the encounters stay on the held-out seeds)")
      ->capture_default_str();
  experiments::RobustExplainConfig& r = o->robust;
  cmd->add_option("--hero", r.protocol.hero, "Robust: the Hero checkpoint")->capture_default_str();
  cmd->add_option("--encounters", r.protocol.episodes,
                  "Robust: generated encounters, each flown against every opponent")
      ->capture_default_str();
  cmd->add_option("--draws", r.draws, "Robust: random networks of the randomisation check")
      ->capture_default_str();
  cmd->add_option("--splits", r.splits, "Robust: random halves of the encounters")
      ->capture_default_str();
  cmd->add_option("--max-decisions", r.max_decisions,
                  "Robust: decisions sampled for the randomisation check")
      ->capture_default_str();
  cmd->add_option("--robust-scenario", r.protocol.scenario,
                  "Robust: the generated-encounter scenario file")
      ->capture_default_str();
  cmd->add_option("--out", o->out,
                  "Output folder (paper: JSON, CSV, PNG, report.html, required; robust: "
                  "metrics.json and CSVs)");
  cmd->add_flag("--json", o->json, "Print the summary metrics as JSON on stdout");
  cmd->add_flag("--log-pi", c.log_pi,
                "Saliency target log pi(a|s) instead of the chosen action's logit");
  cmd->add_flag("--no-plots", o->no_plots, "Skip the matplotlib figures");
  cmd->add_option("--scenario-dir", c.scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", c.policy_dir, "Folder of the trained checkpoints and logs")
      ->capture_default_str();
  cmd->callback([o, scenario, &exit_code] {
    o->scenario_given = scenario->count() > 0;
    exit_code = runExplain(*o);
  });
}

}  // namespace utm::tools
