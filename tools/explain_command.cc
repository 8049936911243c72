// `utm explain --scenario {1,2} [--episodes N] --out DIR [--json]`: the XAI report of a Phase 3
// Hero policy (tools/experiments/explain_run.h), written by xai/report_writer.h.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/experiments/explain_run.h"
#include "tools/progress.h"
#include "xai/report_writer.h"

namespace utm::tools {

namespace {

struct ExplainCliOptions {
  experiments::ExplainRunConfig config;
  std::string out;
  bool json = false;
  bool no_plots = false;
};

int runExplain(const ExplainCliOptions& o) {
  const experiments::ExplainRunConfig& c = o.config;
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
    const std::string script = o.no_plots ? "" : std::string(UTM_SOURCE_DIR) + "/tools/plot_xai.py";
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
    std::cout << xai::summaryJson(rep).dump(2) << "\n";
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
  auto* cmd = app.add_subcommand(
      "explain",
      "Explain a Phase 3 Hero policy: the paper's ten XAI methods, Table III, sanity checks, "
      "figures and report.html");
  cmd->add_option("--scenario", c.scenario, "Phase 3 scenario: 1 or 2")->required();
  cmd->add_option("--episodes", c.episodes, "Evaluation episodes")->capture_default_str();
  cmd->add_option("--seed", c.seed, "Seed of the episodes and of the XAI sampling")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (JSON, CSV, PNG, report.html)")->required();
  cmd->add_flag("--json", o->json, "Print the summary metrics as JSON on stdout");
  cmd->add_flag("--log-pi", c.log_pi,
                "Saliency target log pi(a|s) instead of the chosen action's logit");
  cmd->add_flag("--no-plots", o->no_plots, "Skip the matplotlib figures");
  cmd->add_option("--scenario-dir", c.scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", c.policy_dir, "Folder of the trained checkpoints and logs")
      ->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = runExplain(*o); });
}

}  // namespace utm::tools
