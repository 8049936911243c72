// `utm sweep CORRIDOR (--densities LIST | --protocol standard) [--seeds N]
// [--controller hero|fleet|hybrid|mvp|mvp-moves|orca|guard|none]... --out DIR [--json]
// [--threads N] [--policy FILE] [--fleet-policy FILE] [--interceptor policy|pursuit]
// [--adversary-policy FILE]
// [--steady-fraction F] [--resume]`: runs every density x seed x controller of a corridor
// (tools/experiments/sweep.h; interceptors fly the Adversary policy by default,
// policy::InterceptorMode), writes DIR/sweep.csv and DIR/sweep.json (every metric per density
// and controller, mean over seeds and 95 % interval, with the XAI scores per density; the JSON
// also every run), DIR/sweep_runs.csv (every run), DIR/sweep_parameters.csv (each controller's
// parameters, also in sweep.json), DIR/report.md (who wins where,
// tools/experiments/sweep_report.h) and PNG plots through tools/plot_sweep.py. --protocol
// standard presets densities, seeds and controllers (experiments::standardProtocol); explicit
// flags override it. Every finished run is journaled in DIR/sweep.journal as it ends
// (tools/experiments/sweep_journal.h) and every output is written atomically, so a killed
// sweep continues with --resume (same arguments) to the outputs of an uninterrupted one.
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"
#include "tools/commands.h"
#include "tools/data_paths.h"
#include "tools/experiments/atomic_file.h"
#include "tools/experiments/json_text.h"
#include "tools/experiments/sweep.h"
#include "tools/experiments/sweep_journal.h"
#include "tools/experiments/sweep_report.h"
#include "tools/kind_hint.h"

namespace utm::tools {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  experiments::SweepConfig config;
  std::vector<std::string> controllers;
  std::string protocol;                ///< "" or "standard"
  int seeds = 0;                       ///< --seeds; 0: not given (the protocol's, else 1)
  std::string interceptor = "policy";  ///< policy::InterceptorMode name
  std::string out;
  bool json = false;
  bool plots = true;
  bool resume = false;  ///< continue the journal of an interrupted sweep in `out`
};

// Writes what `write` prints to `file` atomically.
template <typename Write>
void writeOutput(const fs::path& file, Write write) {
  std::ostringstream s;
  write(s);
  experiments::writeFileAtomically(file, s.str());
}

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
  const std::string script = shippedPath("tools/plot_sweep.py");
  const char* env = std::getenv("UTM_PYTHON");
  const std::string py = env != nullptr                   ? env
                         : fs::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                          : "python3";
  const std::string cmd = fmt::format("'{}' '{}' '{}' '{}' >&2", py, script, csv.string(), out);
  if (std::system(cmd.c_str()) != 0) std::cerr << "utm sweep: plotting failed (" << cmd << ")\n";
}

int runSweep(SweepOptions& o) {
  experiments::SweepConfig& c = o.config;
  if (!o.protocol.empty()) {
    const experiments::SweepConfig preset = experiments::standardProtocol(c.corridor);
    if (c.densities.empty()) c.densities = preset.densities;
    if (o.seeds == 0) o.seeds = preset.seeds;
    if (o.controllers.empty()) c.modes = preset.modes;
  }
  if (c.densities.empty()) throw std::invalid_argument("--densities or --protocol is required");
  c.seeds = o.seeds > 0 ? o.seeds : 1;
  for (const std::string& name : o.controllers) {
    c.modes.push_back(policy::parseAvoidanceMode(name));
  }
  o.config.interceptors = policy::parseInterceptorMode(o.interceptor);
  // Paths are written into sweep.json and report.md: they must be text (before any work).
  for (const auto& [flag, path] :
       {std::pair<const char*, const std::string&>{"corridor", c.corridor},
        {"--policy", c.policy},
        {"--fleet-policy", c.fleet_policy},
        {"--adversary-policy", c.adversary_policy},
        {"--out", o.out}}) {
    if (!scenario::isCleanUtf8(path)) {
      throw std::invalid_argument(
          fmt::format("{} {}: the file name is not valid UTF-8 (or holds control characters)", flag,
                      scenario::quoteText(path)));
    }
  }
  const experiments::SweepJournal journal(o.out, o.config, o.resume);
  if (journal.recordedRuns() > 0) {
    std::cerr << fmt::format("utm sweep: resuming, {} runs recorded in {}\n",
                             journal.recordedRuns(), journal.dir().string());
  }
  const experiments::SweepResult result =
      experiments::runSweep(o.config, printJob, journal.store());
  const fs::path dir(o.out);
  fs::create_directories(dir);
  const fs::path csv = dir / "sweep.csv";
  writeOutput(csv, [&](std::ostream& f) { experiments::writeSweepCsv(result, f); });
  writeOutput(dir / "sweep_runs.csv",
              [&](std::ostream& f) { experiments::writeSweepRunsCsv(result, f); });
  writeOutput(dir / "sweep_parameters.csv",
              [&](std::ostream& f) { experiments::writeSweepParametersCsv(result, f); });
  writeOutput(dir / "report.md",
              [&](std::ostream& f) { experiments::writeSweepReport(result, f); });
  const nlohmann::json table = experiments::sweepJson(result);
  writeOutput(dir / "sweep.json",
              [&](std::ostream& f) { f << experiments::jsonText(table) << "\n"; });
  journal.remove();
  if (o.plots) plot(csv, o.out);
  if (o.json)
    std::cout << experiments::jsonText(table) << "\n";
  else
    std::cout << "wrote " << csv.string()
              << ", sweep_runs.csv, sweep_parameters.csv, sweep.json and report.md\n";
  return kExitOk;
}

}  // namespace

void addSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  experiments::SweepConfig& c = o->config;
  // Shipped data by default (tools/data_paths.h); paths given as options keep their meaning.
  c.policy = shippedPath(c.policy);
  c.fleet_policy = shippedPath(c.fleet_policy);
  c.adversary_policy = shippedPath(c.adversary_policy);
  CLI::App* cmd = app.add_subcommand("sweep", "Density sweep of a corridor per controller");
  cmd->add_option("corridor", c.corridor, "corridor file (.pbtxt)")->required();
  cmd->add_option("--densities", c.densities,
                  "flights per run (comma list; required without --protocol)")
      ->delimiter(',');
  cmd->add_option("--protocol", o->protocol,
                  "standard: densities 50,100,200,400,700,1000, 10 seeds, controllers none, mvp, "
                  "mvp-moves, orca, fleet, hybrid (explicit --densities, --seeds, --controller "
                  "override)")
      ->check(CLI::IsMember({"standard"}));
  cmd->add_option("--seeds", o->seeds, "seeds per density (default 1; 95 % intervals need >= 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--controller", o->controllers,
                  "fleet (the dense-traffic set-network policy), hybrid (fleet with an MVP "
                  "shield), hero (the corridor-trained three-agent Hero), mvp (velocity "
                  "commands), mvp-moves (MVP on the six moves), orca (ORCA-3D, velocity "
                  "commands), guard (the route follower through the fleet policy's one-step "
                  "collision guard), none (repeatable; default fleet, mvp, none; 'none' is the "
                  "domino effect reference)");
  cmd->add_option("--steady-fraction", c.steady_fraction,
                  "steady-state window: from the first to the last step with at least this "
                  "fraction of the peak airborne count, in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--json", o->json, "print the JSON table");
  cmd->add_option("--threads", c.threads, "parallel runs")->check(CLI::PositiveNumber);
  cmd->add_option("--fleet-policy", c.fleet_policy,
                  "fleet-policy checkpoint of --controller fleet / hybrid (utm train --phase "
                  "fleet)")
      ->capture_default_str();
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
  cmd->add_option("--xai-samples", c.xai_samples, "sampled Hero decisions per run")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  cmd->add_flag("!--no-plots", o->plots, "skip the PNG plots");
  cmd->add_flag("--resume", o->resume,
                "continue an interrupted sweep from DIR/sweep.journal (same arguments; runs "
                "already finished are not flown again)");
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
