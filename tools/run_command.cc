#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "policy/checkpoint.h"
#include "policy/controller_factory.h"
#include "policy/episode_runner.h"
#include "policy/episode_stats.h"
#include "policy/policy_controller.h"
#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"
#include "tools/commands.h"
#include "tools/experiments/json_text.h"
#include "tools/fcd_explainer.h"
#include "tools/loaded_scenario.h"
#include "tools/progress.h"
#include "tools/run_summary.h"
#include "utm/fcd_writer.h"

namespace utm::tools {

namespace {

// Largest FCD output `utm run` writes [bytes] (1 GiB), estimated before simulating at
// kFcdBytesPerLine per drone and step (a vehicle line is ~140 bytes; the bound is an upper one).
constexpr double kMaxFcdBytes = 1024.0 * 1024.0 * 1024.0;
constexpr double kFcdBytesPerLine = 200.0;
// The work of one `utm run`, FCD or not: episodes x max_steps x drones <= 1e9 drone-steps (about
// an hour of policy decisions at the worst).
constexpr double kMaxRunDroneSteps = 1e9;

struct RunOptions {
  std::string file;
  std::optional<std::uint64_t> seed;
  int episodes = 1;
  std::string fcd_output;
  std::string summary_json;
  bool json = false;
  bool fcd_explain = false;
};

void printSummary(const World& world, std::uint64_t seed, const policy::EpisodeStats& st) {
  auto line = [&](const char* what, int n) {
    std::cout << fmt::format("  {:<10} {:>6}  {:6.1f}%\n", what, n,
                             100.0 * n / std::max(1, st.episodes));
  };
  std::cout << fmt::format("scenario {}  seed {}  episodes {}\n", world.name, seed, st.episodes);
  line("goal", st.goals);
  line("collision", st.collisions);
  line("timeout", st.timeouts);
  auto dist = [](double d) { return std::isfinite(d) ? fmt::format("{:.2f} m", d) : "n/a"; };
  std::cout << fmt::format("  min separation: {} (adversary {}, friend {})\n",
                           dist(st.minSeparation()), dist(st.min_sep_adversary),
                           dist(st.min_sep_friend));
  std::cout << fmt::format("  mean steps {:.1f}  geofence violations {}  adversary passes {}\n",
                           st.meanSteps(), st.geofence_hits, st.passes);
}

/// Wraps every policy-flown drone's controller so that it reports its decisions into
/// `attributes` (see tools/fcd_explainer.h). Throws when a checkpoint cannot be loaded.
void explainPolicyDrones(const scenario::Scenario& s,
                         std::vector<std::unique_ptr<policy::Controller>>& controllers,
                         std::vector<std::string>& attributes) {
  std::map<std::string, policy::Checkpoint> cache;
  for (int i = 0; i < s.agent_size(); ++i) {
    const scenario::Controller& c = s.agent(i).controller();
    if (!c.has_policy()) continue;
    const std::string& path = c.policy().checkpoint();
    auto it = cache.find(path);
    if (it == cache.end()) it = cache.emplace(path, policy::loadCheckpoint(path)).first;
    controllers[i] = std::make_unique<ExplainingController>(
        std::make_unique<policy::PolicyController>(it->second, c.policy().greedy()), it->second,
        attributes);
  }
}

int runScenario(const RunOptions& opt) {
  std::optional<LoadedScenario> loaded = loadForSimulation(opt.file);
  if (!loaded) return kExitBadInput;
  const scenario::Scenario& s = loaded->file;
  World& world = loaded->world;
  std::vector<std::unique_ptr<policy::Controller>>& controllers = loaded->controllers;
  if (opt.episodes < 1) {
    std::cerr << "--episodes must be >= 1 (got " << opt.episodes << ")\n";
    return kExitBadInput;
  }
  const double drone_steps = double(opt.episodes) * world.sim.max_steps * world.size();
  if (drone_steps > kMaxRunDroneSteps) {
    std::cerr << fmt::format(
        "--episodes = {}: {} episodes x {} steps (simulation.max_steps) x {} drones is up to "
        "{:.3g} drone-steps, more than the limit of {:.0g} (fewer --episodes, or run them in "
        "several invocations with different --seed)\n",
        opt.episodes, opt.episodes, world.sim.max_steps, world.size(), drone_steps,
        kMaxRunDroneSteps);
    return kExitBadInput;
  }
  const std::string fcd_path = !opt.fcd_output.empty() ? opt.fcd_output : s.outputs().fcd_output();
  // The FCD output is bounded before anything is written: episodes x steps x drones lines.
  const double fcd_bytes = kFcdBytesPerLine * opt.episodes * world.sim.max_steps * world.size();
  if (!fcd_path.empty() && fcd_bytes > kMaxFcdBytes) {
    const scenario::ScenarioError e = scenario::locateBuildError(
        scenario::ScenarioError(
            opt.file, 0, 0, "simulation.max_steps",
            fmt::format("simulation.max_steps = {}: {} episode(s) x {} steps x {} drones could "
                        "write about {} MiB of FCD, more than the limit of {} MiB (fewer "
                        "--episodes or steps, or no FCD output)",
                        world.sim.max_steps, opt.episodes, world.sim.max_steps, world.size(),
                        std::llround(fcd_bytes / (1 << 20)),
                        std::llround(kMaxFcdBytes / (1 << 20)))),
        scenario::Scenario::descriptor());
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  // --fcd-explain: policy-flown drones report their decision and its top-3 salient features.
  std::vector<std::string> attributes(world.size());
  if (opt.fcd_explain) {
    try {
      explainPolicyDrones(s, controllers, attributes);
    } catch (const std::exception& e) {
      std::cerr << opt.file << ": error: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  const std::uint64_t seed = opt.seed.value_or(world.seed);
  const std::string json_path =
      !opt.summary_json.empty() ? opt.summary_json : s.outputs().summary_json();

  std::ofstream fcd_file;
  std::unique_ptr<FcdWriter> fcd;
  if (!fcd_path.empty()) {
    fcd_file.open(fcd_path);
    if (!fcd_file) {
      std::cerr << fcd_path << ": error: cannot write FCD output\n";
      return kExitFailure;
    }
    fcd = std::make_unique<FcdWriter>(fcd_file);
  }

  const auto raw = policy::rawPointers(controllers);
  policy::EpisodeStats stats;
  ProgressBar progress(opt.episodes, "run");
  double time_offset = 0.0;
  for (int k = 0; k < opt.episodes; ++k) {
    const std::string suffix = opt.episodes > 1 ? fmt::format("_e{}", k) : std::string();
    double last_time = 0.0;
    const std::uint64_t episode_seed = deriveSeed(seed, k);
    const std::shared_ptr<const World> generated =
        loaded->encounters ? loaded->encounters->generate(episode_seed) : nullptr;
    const World& episode_world = generated ? *generated : world;
    policy::StepCallback on_step;
    if (fcd) {
      std::fill(attributes.begin(), attributes.end(), std::string());
      on_step = [&](const SimState& st) {
        fcd->writeStep(episode_world, st, time_offset + st.time, suffix,
                       opt.fcd_explain ? &attributes : nullptr);
        last_time = st.time;
      };
    }
    stats.add(policy::runEpisode(episode_world, raw, episode_seed, on_step));
    time_offset += last_time + world.sim.dt;
    progress.update(k + 1, fmt::format("goal {:.1f}%", 100.0 * stats.goalRate()));
  }
  if (fcd) fcd->close();

  const nlohmann::ordered_json summary = runSummaryJson(world, seed, stats);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << experiments::jsonText(summary) << "\n";
    if (!out) {
      std::cerr << json_path << ": error: cannot write summary\n";
      return kExitFailure;
    }
  }
  if (opt.json) {
    std::cout << experiments::jsonText(summary) << "\n";
  } else {
    printSummary(world, seed, stats);
  }
  return kExitOk;
}

}  // namespace

void addRunCommand(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Simulate a scenario and summarise the episodes");
  cmd->add_option("FILE", opt->file, "Scenario file (.pbtxt)")->required();
  cmd->add_option("--seed", opt->seed, "Base seed (default: the scenario's seed)");
  cmd->add_option("--episodes", opt->episodes, "Number of episodes")->capture_default_str();
  cmd->add_option("--fcd-output", opt->fcd_output,
                  "Write SUMO FCD XML trajectories here (default: the scenario's outputs)");
  cmd->add_option("--summary-json", opt->summary_json,
                  "Write the JSON summary to this file (default: the scenario's outputs)");
  cmd->add_flag("--json", opt->json, "Print the summary as JSON on stdout");
  cmd->add_flag("--fcd-explain", opt->fcd_explain,
                "Add xai_action and xai_top1..3 (most salient features of the decision that led "
                "to each position) to policy-flown drones in the FCD output");
  cmd->callback([opt, &exit_code] { exit_code = runScenario(*opt); });
}

}  // namespace utm::tools
