// `utm regress DIR [--update]`: batch scenario regression. Every scenario file NAME.pbtxt in DIR
// (three-agent scenarios; corridor scenarios are named NAME.corridor.pbtxt) with a golden file
// NAME.golden.json beside it is run and its metrics compared with the golden values:
//   three-agent: one episode with the scenario's own (scripted) controllers and seed;
//   corridor: the fleet from the file's seed, once with MVP and once with "none", interceptors
//   in pursuit (scripted baselines, so goldens never depend on retrained policies).
// A metric passes when |actual - golden| <= abs + rel * |golden| (tolerances stored in the
// golden file, default abs 1e-9, rel 1e-6; counts are compared the same way, i.e. exactly).
// Prints one line per scenario (PASS / FAIL / NEW with the first metric that moved) and exits 1
// on any failure or missing golden. --update rewrites every golden file from the current run.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "policy/controller_factory.h"
#include "policy/episode_runner.h"
#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tools/commands.h"

namespace utm::tools {
namespace {

namespace fs = std::filesystem;
using Metrics = std::map<std::string, double>;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

Metrics runThreeAgent(const fs::path& file) {
  const scenario::Scenario s = scenario::loadScenario(file);
  const World world = scenario::buildWorld(s, file.string());
  auto owned = policy::makeControllers(s, world);
  const auto ctrls = policy::rawPointers(owned);
  const policy::EpisodeSummary e = policy::runEpisode(world, ctrls, world.seed);
  return {{"outcome", static_cast<double>(e.outcome)},
          {"collision_kind", static_cast<double>(e.collision)},
          {"steps", double(e.steps)},
          {"min_sep_adversary", finiteOr(e.min_sep_adversary, -1.0)},
          {"min_sep_friend", finiteOr(e.min_sep_friend, -1.0)},
          {"geofence_hits", double(e.geofence_hits)},
          {"passes", double(e.passes)},
          {"engaged", e.engaged ? 1.0 : 0.0},
          {"hero_flown_m", e.hero_flown}};
}

Metrics runCorridor(const fs::path& file) {
  const scenario::CorridorScenario c = scenario::loadCorridor(file);
  const Fleet fleet = scenario::buildCorridorFleet(c, c.seed(), {}, file.string());
  Metrics out;
  out["drones"] = fleet.size();
  for (const auto mode : {policy::AvoidanceMode::kMvp, policy::AvoidanceMode::kNone}) {
    // Scripted interceptors (pursuit), so that goldens never depend on retrained policies.
    const policy::FleetRunResult r =
        policy::runFleet(fleet, mode, nullptr, deriveSeed(c.seed(), 0), {}, DetectionMode::kGrid,
                         policy::InterceptorMode::kPursuit);
    const RunMetrics& m = r.metrics;
    const std::string p = std::string(policy::avoidanceModeName(mode)) + ".";
    out[p + "steps"] = r.steps;
    out[p + "peak_airborne"] = r.peak_airborne;
    out[p + "collisions"] = double(m.collisions);
    out[p + "nmac_events"] = double(m.nmac_events);
    out[p + "loss_events"] = double(m.loss_events);
    out[p + "conflicts"] = double(m.conflicts);
    out[p + "los_pair_time_s"] = m.los_pair_time_s;
    out[p + "max_severity"] = m.max_severity;
    out[p + "mean_severity"] = m.mean_severity;
    out[p + "intrusion_prevention_rate"] = m.intrusion_prevention_rate;
    out[p + "geofence_violations"] = double(m.geofence_violations);
    out[p + "goals_reached"] = double(m.goals_reached);
    out[p + "goal_rate"] = m.goal_rate;
    out[p + "mean_path_efficiency"] = finiteOr(m.mean_path_efficiency, -1.0);
    out[p + "mean_delay_s"] = finiteOr(m.mean_delay_s, -1.0);
  }
  return out;
}

struct Options {
  std::string dir;
  bool update = false;
};

int runRegress(const Options& o) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.dir)) {
    if (e.is_regular_file() && e.path().extension() == ".pbtxt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::cerr << "utm regress: no .pbtxt files in " << o.dir << "\n";
    return kExitBadInput;
  }
  int failed = 0;
  std::cout << fmt::format("{:<40} {:<6} {:>8}  {}\n", "scenario", "result", "time_s", "detail");
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    const std::string stem = name.substr(0, name.size() - 6);  // drop ".pbtxt"
    const fs::path golden = file.parent_path() / (stem + ".golden.json");
    const auto t0 = std::chrono::steady_clock::now();
    Metrics actual;
    try {
      actual = endsWith(name, ".corridor.pbtxt") ? runCorridor(file) : runThreeAgent(file);
    } catch (const std::exception& e) {
      std::cout << fmt::format("{:<40} {:<6} {:>8}  {}\n", stem, "ERROR", "-", e.what());
      ++failed;
      continue;
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.update) {
      nlohmann::json g;
      g["scenario"] = name;
      g["tolerance"] = {{"abs", 1e-9}, {"rel", 1e-6}};
      g["metrics"] = actual;
      std::ofstream(golden) << g.dump(2) << "\n";
      std::cout << fmt::format("{:<40} {:<6} {:>8.2f}  {} metrics written\n", stem, "UPDATE", secs,
                               actual.size());
      continue;
    }
    if (!fs::exists(golden)) {
      std::cout << fmt::format("{:<40} {:<6} {:>8.2f}  no golden file {}\n", stem, "NEW", secs,
                               golden.filename().string());
      ++failed;
      continue;
    }
    nlohmann::json g;
    std::ifstream(golden) >> g;
    const double abs_tol = g["tolerance"].value("abs", 1e-9);
    const double rel_tol = g["tolerance"].value("rel", 1e-6);
    std::string detail;
    int moved = 0;
    for (const auto& [k, v] : g["metrics"].items()) {
      const double want = v.get<double>();
      const auto it = actual.find(k);
      if (it == actual.end()) {
        if (detail.empty()) detail = k + ": missing";
        ++moved;
        continue;
      }
      if (!(std::abs(it->second - want) <= abs_tol + rel_tol * std::abs(want))) {
        if (detail.empty()) detail = fmt::format("{}: {} -> {}", k, want, it->second);
        ++moved;
      }
    }
    if (moved > 1) detail += fmt::format(" (+{} more)", moved - 1);
    std::cout << fmt::format("{:<40} {:<6} {:>8.2f}  {}\n", stem, moved ? "FAIL" : "PASS", secs,
                             moved ? detail : fmt::format("{} metrics", actual.size()));
    failed += moved ? 1 : 0;
  }
  std::cout << fmt::format("{} scenarios, {} failed\n", files.size(), failed);
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

void addRegressCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("regress", "Run every scenario in DIR and compare with golden metrics");
  cmd->add_option("dir", o->dir, "regression folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_flag("--update", o->update, "rewrite the golden files from this run");
  cmd->callback([o, &exit_code] {
    try {
      exit_code = runRegress(*o);
    } catch (const std::exception& e) {
      std::cerr << "utm regress: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace utm::tools
