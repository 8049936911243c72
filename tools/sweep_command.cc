// `utm sweep CORRIDOR --densities LIST [--seeds N] [--controller hero|mvp|mvp-moves|orca|none]...
// --out DIR [--json] [--threads N] [--policy FILE] [--interceptor policy|pursuit]
// [--adversary-policy FILE]`: runs every density x seed x controller of a corridor
// (tools/experiments/sweep.h; interceptors fly the Adversary policy by default,
// policy::InterceptorMode), writes DIR/sweep.csv and DIR/sweep.json (every metric per density
// and controller, mean over seeds, with the XAI scores per density), DIR/sweep_parameters.csv
// (each controller's parameters, also in sweep.json) and PNG plots through tools/plot_sweep.py.
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/experiments/sweep.h"
#include "tools/kind_hint.h"

namespace utm::tools {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  experiments::SweepConfig config;
  std::vector<std::string> controllers;
  std::string interceptor = "policy";  ///< policy::InterceptorMode name
  std::string out;
  bool json = false;
  bool plots = true;
};

void printJob(const experiments::SweepJobReport& j) {
  const policy::FleetRunResult& r = *j.result;
  std::cerr << fmt::format(
      "[{}/{}] density {} seed {} {}: {} drones, {} steps, {} LoS, {} collisions, goal rate "
      "{:.3f}\n",
      j.done, j.total, j.density, j.seed, policy::avoidanceModeName(j.mode), r.drones, r.steps,
      r.metrics.loss_events, r.metrics.collisions, r.metrics.goal_rate);
}

// PNG plots of sweep.csv through tools/plot_sweep.py (Debian's python3 has matplotlib;
// UTM_PYTHON overrides the interpreter). A failure is reported, not fatal.
void plot(const fs::path& csv, const std::string& out) {
  const std::string script = std::string(UTM_SOURCE_DIR) + "/tools/plot_sweep.py";
  const char* env = std::getenv("UTM_PYTHON");
  const std::string py = env != nullptr                   ? env
                         : fs::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                          : "python3";
  const std::string cmd = fmt::format("'{}' '{}' '{}' '{}' >&2", py, script, csv.string(), out);
  if (std::system(cmd.c_str()) != 0) std::cerr << "utm sweep: plotting failed (" << cmd << ")\n";
}

int runSweep(SweepOptions& o) {
  for (const std::string& c : o.controllers) {
    o.config.modes.push_back(policy::parseAvoidanceMode(c));
  }
  o.config.interceptors = policy::parseInterceptorMode(o.interceptor);
  const experiments::SweepResult result = experiments::runSweep(o.config, printJob);
  fs::create_directories(o.out);
  const fs::path csv = fs::path(o.out) / "sweep.csv";
  {
    std::ofstream f(csv);
    experiments::writeSweepCsv(result, f);
  }
  {
    std::ofstream f(fs::path(o.out) / "sweep_parameters.csv");
    experiments::writeSweepParametersCsv(result, f);
  }
  const nlohmann::json table = experiments::sweepJson(result);
  std::ofstream(fs::path(o.out) / "sweep.json") << table.dump(2) << "\n";
  if (o.plots) plot(csv, o.out);
  if (o.json)
    std::cout << table.dump(2) << "\n";
  else
    std::cout << "wrote " << csv.string() << ", sweep_parameters.csv and sweep.json\n";
  return kExitOk;
}

}  // namespace

void addSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  experiments::SweepConfig& c = o->config;
  CLI::App* cmd = app.add_subcommand("sweep", "Density sweep of a corridor per controller");
  cmd->add_option("corridor", c.corridor, "corridor file (.pbtxt)")->required();
  cmd->add_option("--densities", c.densities, "flights per run (comma list)")
      ->delimiter(',')
      ->required();
  cmd->add_option("--seeds", c.seeds, "seeds per density")->check(CLI::PositiveNumber);
  cmd->add_option("--controller", o->controllers,
                  "hero, mvp (velocity commands), mvp-moves (MVP on the six moves), orca "
                  "(ORCA-3D, velocity commands), none (repeatable; default hero, mvp, none)");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--json", o->json, "print the JSON table");
  cmd->add_option("--threads", c.threads, "parallel runs")->check(CLI::PositiveNumber);
  cmd->add_option("--policy", c.policy,
                  "Hero checkpoint (default: the corridor-trained Hero; "
                  "policy/paper/hero_scenario2.ckpt for the template Hero)")
      ->capture_default_str();
  cmd->add_option("--interceptor", o->interceptor,
                  "interceptors fly the Adversary policy or scripted pursuit")
      ->check(CLI::IsMember({"policy", "pursuit"}))
      ->capture_default_str();
  cmd->add_option("--adversary-policy", c.adversary_policy,
                  "Adversary checkpoint (--interceptor policy)")
      ->capture_default_str();
  cmd->add_option("--xai-samples", c.xai_samples, "sampled Hero decisions per run");
  cmd->add_flag("!--no-plots", o->plots, "skip the PNG plots");
  cmd->callback([o, &exit_code] {
    try {
      exit_code = runSweep(*o);
    } catch (const scenario::ScenarioError& e) {
      std::cerr << loadErrorMessage(e) << "\n";
      exit_code = kExitBadInput;
    } catch (const std::invalid_argument& e) {
      std::cerr << "utm sweep: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "utm sweep: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace utm::tools
