// `utm bench-fleet [--json]`: cost of one full fleet step at 100, 1,000 and 10,000 drones at
// constant density, single-threaded, with grid and brute-force conflict detection, and the
// ratio (tools/experiments/fleet_bench.h). Figures: docs/corridors.md.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "tools/commands.h"
#include "tools/data_paths.h"
#include "tools/experiments/fleet_bench.h"
#include "tools/experiments/json_text.h"

namespace utm::tools {
namespace {

struct FleetBenchOptions {
  experiments::FleetBenchConfig config;
  bool json = false;
};

int runFleetBench(const FleetBenchOptions& o) {
  const experiments::FleetBenchConfig& c = o.config;
  // Table rows as each size finishes; the header once the policy sources are known.
  const auto print_row = [&](const experiments::FleetBenchResult& res) {
    if (o.json) return;
    if (res.rows.size() == 1) {
      std::cout << fmt::format(
          "Fleet step at {} drones/km^2 ({:.0f} % interceptors), single thread ({} for "
          "fleet_ms), policy: {}, adversary policy: {}, fleet policy: {}, dense kernel: {}\n"
          "{:>7} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>8} {:>10}\n",
          c.density_per_km2, 100.0 * c.interceptor_share, c.threads, res.policy_source,
          res.adversary_source, res.fleet_source, res.dense_kernel, "drones", "step_ms", "decide",
          "advance", "us/drone", "candidates", "brute_ms", "ratio", "fleet_ms");
    }
    const experiments::FleetBenchRow& r = res.rows.back();
    const experiments::FleetStepTiming& g = r.grid;
    std::cout << fmt::format(
                     "{:>7} {:>10.3f} {:>10.3f} {:>10.3f} {:>12.3f} {:>12} {:>12.3f} {:>8.1f} "
                     "{:>10.3f}\n",
                     r.drones, g.step_ms, g.decide_ms, g.advance_ms, 1000.0 * g.step_ms / r.drones,
                     g.candidates, r.brute.step_ms, r.brute.step_ms / g.step_ms, r.fleet.step_ms)
              << std::flush;
  };
  const experiments::FleetBenchResult res = experiments::runFleetBench(c, print_row);
  if (!o.json) return kExitOk;
  nlohmann::json out;
  out["fleet"]["density_per_km2"] = c.density_per_km2;
  out["fleet"]["policy"] = res.policy_source;
  out["fleet"]["adversary_policy"] = res.adversary_source;
  out["fleet"]["fleet_policy"] = res.fleet_source;
  out["fleet"]["interceptor_share"] = c.interceptor_share;
  out["fleet"]["threads"] = 1;  // the Hero and brute-force rows
  out["fleet"]["fleet_policy_threads"] = c.threads;
  out["fleet"]["dense_kernel"] = res.dense_kernel;
  for (const experiments::FleetBenchRow& r : res.rows) {
    nlohmann::json& j = out["fleet"][std::to_string(r.drones)];
    j["interceptors"] = r.interceptors;
    j["step_ms"] = r.grid.step_ms;
    j["decide_ms"] = r.grid.decide_ms;
    j["advance_ms"] = r.grid.advance_ms;
    j["per_drone_us"] = 1000.0 * r.grid.step_ms / r.drones;
    j["candidate_pairs"] = r.grid.candidates;
    j["encounters"] = r.grid.encounters;
    j["bruteforce_step_ms"] = r.brute.step_ms;
    j["bruteforce_advance_ms"] = r.brute.advance_ms;
    j["bruteforce_ratio"] = r.brute.step_ms / r.grid.step_ms;
    j["fleet_policy_step_ms"] = r.fleet.step_ms;
    j["fleet_policy_decide_ms"] = r.fleet.decide_ms;
  }
  std::cout << experiments::jsonText(out) << "\n";
  return kExitOk;
}

}  // namespace

int runFleetBenchDefault(bool json) {
  FleetBenchOptions o;
  o.json = json;
  return runFleetBench(o);
}

void addFleetBenchCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<FleetBenchOptions>();
  experiments::FleetBenchConfig& c = o->config;
  // Shipped data by default (tools/data_paths.h); paths given as options keep their meaning.
  c.policy = shippedPath(c.policy);
  c.adversary_policy = shippedPath(c.adversary_policy);
  c.fleet_policy = shippedPath(c.fleet_policy);
  CLI::App* cmd = app.add_subcommand(
      "bench-fleet", "Fleet step cost at 100/1,000/10,000 drones (grid vs brute-force detection)");
  cmd->add_flag("--json", o->json, "print JSON (fleet.<N>.step_ms, fleet.<N>.bruteforce_step_ms)");
  cmd->add_option("--sizes", c.sizes, "fleet sizes")->delimiter(',');
  cmd->add_option("--density", c.density_per_km2, "drones per km^2 (constant across sizes)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--steps", c.steps, "timed steps per size")->check(CLI::PositiveNumber);
  cmd->add_option("--policy", c.policy, "Hero checkpoint (fresh net when missing)");
  cmd->add_option("--adversary-policy", c.adversary_policy,
                  "Adversary checkpoint for the interceptors (fresh net when missing)");
  cmd->add_option("--interceptors", c.interceptor_share,
                  "share of the drones that are interceptors, [0, 1)")
      ->capture_default_str();
  cmd->add_option("--threads", c.threads,
                  "threads of the fleet-policy step (fleet_ms; results identical at any count)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([o, &exit_code] {
    try {
      exit_code = runFleetBench(*o);
    } catch (const std::exception& e) {
      std::cerr << "utm bench-fleet: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace utm::tools
