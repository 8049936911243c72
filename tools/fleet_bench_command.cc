// `utm bench-fleet [--json]`: cost of one full fleet step (conflict detection + intruder
// selection + observations + one batched Hero forward pass + one batched Adversary forward pass
// for the interceptors + kinematics) at 100, 1,000 and 10,000 drones at constant density,
// single-threaded; the same step with brute-force all-pairs conflict detection, and the ratio.
// Figures: docs/corridors.md.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/dense_kernel.h"
#include "policy/fleet_controller.h"
#include "tools/commands.h"
#include "utm/actions.h"
#include "utm/feature_schema.h"
#include "utm/rng.h"

namespace utm::tools {
namespace {

using Clock = std::chrono::steady_clock;

struct FleetBenchOptions {
  bool json = false;
  std::vector<int> sizes = {100, 1000, 10000};
  double density_per_km2 = 1000.0;
  int steps = 10;
  int bruteforce_steps = 3;
  std::string policy = "policy/hero_scenario2.ckpt";
  std::string adversary_policy = "policy/adversary_phase2.ckpt";
  double interceptor_share = 0.05;  ///< share of the N drones that are interceptors, [0, 1)
};

/// N drones over a square whose side keeps `density` drones per km^2: round(share x N)
/// interceptors (Adversary policy), each spawned 30 m abeam of a cooperative drone it chases
/// (out of the 4 m pass radius for the whole benchmark), the rest cooperative drones (formation
/// pairs) cruising on straight routes at three levels.
Fleet syntheticFleet(int n, double density_per_km2, double interceptor_share, std::uint64_t seed) {
  const double side = std::sqrt(n / (density_per_km2 * 1e-6));
  Fleet f;
  World& w = f.world;
  w.name = fmt::format("bench-{}", n);
  w.airspace = Aabb{Vec3(0, 0, 0), Vec3(side, side, 60)};
  w.clearance = std::make_shared<const ClearanceMap>(w.airspace, w.obstacles, 1.0);
  w.hero = w.friend_ = w.adversary = -1;
  w.sim.collision_scope = CollisionScope::kAllPairs;
  w.rules.mode = AdversaryMode::kSingleAttack;
  Rng rng(seed);
  const int interceptors = static_cast<int>(std::lround(interceptor_share * n));
  const int coop = n - interceptors;
  for (int i = 0; i < coop; ++i) {
    AgentSpec a;
    a.id = fmt::format("d{}", i);
    const bool wing = (i % 2 == 1);
    if (wing) {
      const AgentSpec& lead = w.agents[i - 1];
      Vec3 dir = lead.goal - lead.start;
      dir.z() = 0;
      dir.normalize();
      const Vec3 off(-dir.y() * 3.0, dir.x() * 3.0, 0.0);
      a.start = (lead.start + off).cwiseMax(w.airspace.lo).cwiseMin(w.airspace.hi);
      a.goal = (lead.goal + off).cwiseMax(w.airspace.lo).cwiseMin(w.airspace.hi);
    } else {
      const double z = 20.0 + 10.0 * static_cast<double>(rng.below(3));
      a.start = Vec3(rng.uniform(0, side), rng.uniform(0, side), z);
      const double ang = rng.uniform(0, 2 * std::numbers::pi);
      a.goal = (a.start + Vec3(std::cos(ang), std::sin(ang), 0) * side)
                   .cwiseMax(w.airspace.lo)
                   .cwiseMin(w.airspace.hi);
    }
    a.route = {a.goal};
    a.nominal_length = (a.goal - a.start).norm();
    w.agents.push_back(a);
    f.kind.push_back(FlightKind::kCooperative);
    f.partner.push_back(wing ? i - 1 : (i + 1 < coop ? i + 1 : -1));
  }
  for (int k = 0; k < interceptors && coop > 0; ++k) {
    const AgentSpec& t = w.agents[(2 * k) % coop];
    const Vec3 dir = (t.goal - t.start).normalized();
    AgentSpec a;
    a.id = fmt::format("i{}", k);
    a.role = Role::kAdversary;
    a.target = (2 * k) % coop;
    a.start = (t.start + 30.0 * Vec3(-dir.y(), dir.x(), 0.0))
                  .cwiseMax(w.airspace.lo)
                  .cwiseMin(w.airspace.hi);
    a.goal = t.start + 30.0 * dir;  // encounter point (frame only while the target is gone)
    a.route = {a.goal};
    a.nominal_length = (a.goal - a.start).norm();
    w.agents.push_back(a);
    f.kind.push_back(FlightKind::kInterceptor);
    f.partner.push_back(-1);
  }
  f.max_steps = 1000000;
  return f;
}

struct Timing {
  double step_ms = 0, detect_ms = 0, decide_ms = 0, advance_ms = 0;
  std::size_t candidates = 0, encounters = 0;
};

Timing timeSteps(const Fleet& f, const policy::Actor& hero, const policy::Actor& adversary,
                 DetectionMode mode, int steps) {
  FleetSim sim(f, 1, mode);
  policy::FleetController c(f, policy::AvoidanceMode::kHero, std::make_unique<policy::Actor>(hero),
                            {}, policy::InterceptorMode::kPolicy,
                            std::make_unique<policy::Actor>(adversary));
  std::vector<int> actions(f.size(), static_cast<int>(Action::kForwardLevel));
  for (int k = 0; k < 3; ++k) {  // warm-up: velocities set, buffers sized
    sim.sense();
    c.decide(sim, actions);
    sim.advance(actions);
  }
  Timing t;
  for (int k = 0; k < steps; ++k) {
    const auto t0 = Clock::now();
    sim.sense();
    const auto t1 = Clock::now();
    c.decide(sim, actions);
    const auto t2 = Clock::now();
    sim.advance(actions);
    const auto t3 = Clock::now();
    t.detect_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    t.decide_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
    t.advance_ms += std::chrono::duration<double, std::milli>(t3 - t2).count();
    t.candidates += sim.detector().stats().candidates;
    t.encounters += sim.encounters().size();
  }
  t.detect_ms /= steps;
  t.decide_ms /= steps;
  t.advance_ms /= steps;
  t.step_ms = t.detect_ms + t.decide_ms + t.advance_ms;
  t.candidates /= steps;
  t.encounters /= steps;
  return t;
}

/// The checkpoint at `path`, or a fresh orthogonal net with `inputs` inputs when it is missing
/// (`source` names which).
std::unique_ptr<policy::Actor> loadOrFresh(const std::string& path, int inputs,
                                           std::string& source) {
  if (std::filesystem::exists(path)) {
    policy::Checkpoint ck = policy::loadCheckpoint(path);
    source = path;
    return std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
  }
  source = "fresh orthogonal init (no checkpoint found)";
  return std::make_unique<policy::Actor>(
      policy::Mlp<float>::orthogonal(policy::paperSizes(inputs, kNumActions), std::sqrt(2.0), 0.01,
                                     1),
      policy::Normalizer(inputs));
}

int runFleetBench(const FleetBenchOptions& o) {
  if (!(o.interceptor_share >= 0.0 && o.interceptor_share < 1.0)) {
    throw std::invalid_argument("--interceptors must be in [0, 1)");
  }
  std::string policy_source, adversary_source;
  const auto hero = loadOrFresh(o.policy, kHeroObsDim, policy_source);
  const auto adversary = loadOrFresh(o.adversary_policy, kAdversaryObsDim, adversary_source);
  nlohmann::json out;
  out["fleet"]["density_per_km2"] = o.density_per_km2;
  out["fleet"]["policy"] = policy_source;
  out["fleet"]["adversary_policy"] = adversary_source;
  out["fleet"]["interceptor_share"] = o.interceptor_share;
  out["fleet"]["threads"] = 1;
  out["fleet"]["dense_kernel"] = policy::denseKernelName(policy::bestDenseKernel());
  if (!o.json) {
    std::cout << fmt::format(
        "Fleet step at {} drones/km^2 ({:.0f} % interceptors), single thread, policy: {}, "
        "adversary policy: {}, dense kernel: {}\n"
        "{:>7} {:>10} {:>10} {:>10} {:>10} {:>12} {:>12} {:>12} {:>8}\n",
        o.density_per_km2, 100.0 * o.interceptor_share, policy_source, adversary_source,
        policy::denseKernelName(policy::bestDenseKernel()), "drones", "step_ms", "detect", "decide",
        "move", "us/drone", "candidates", "brute_ms", "ratio");
  }
  for (const int n : o.sizes) {
    const Fleet f = syntheticFleet(n, o.density_per_km2, o.interceptor_share, 42);
    const Timing g = timeSteps(f, *hero, *adversary, DetectionMode::kGrid, o.steps);
    const Timing b = timeSteps(f, *hero, *adversary, DetectionMode::kBruteForce,
                               n >= 10000 ? o.bruteforce_steps : o.steps);
    nlohmann::json& j = out["fleet"][std::to_string(n)];
    int interceptors = 0;
    for (const FlightKind k : f.kind) interceptors += k == FlightKind::kInterceptor;
    j["interceptors"] = interceptors;
    j["step_ms"] = g.step_ms;
    j["detect_ms"] = g.detect_ms;
    j["decide_ms"] = g.decide_ms;
    j["advance_ms"] = g.advance_ms;
    j["per_drone_us"] = 1000.0 * g.step_ms / n;
    j["candidate_pairs"] = g.candidates;
    j["encounters"] = g.encounters;
    j["bruteforce_step_ms"] = b.step_ms;
    j["bruteforce_detect_ms"] = b.detect_ms;
    j["bruteforce_ratio"] = b.step_ms / g.step_ms;
    if (!o.json) {
      std::cout << fmt::format(
          "{:>7} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.3f} {:>12.3f} {:>12} "
          "{:>12.3f} {:>8.1f}\n",
          n, g.step_ms, g.detect_ms, g.decide_ms, g.advance_ms, 1000.0 * g.step_ms / n,
          g.candidates, b.step_ms, b.step_ms / g.step_ms);
    }
  }
  if (o.json) std::cout << out.dump(2) << "\n";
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
  CLI::App* cmd = app.add_subcommand(
      "bench-fleet", "Fleet step cost at 100/1,000/10,000 drones (grid vs brute-force detection)");
  cmd->add_flag("--json", o->json, "print JSON (fleet.<N>.step_ms, fleet.<N>.bruteforce_step_ms)");
  cmd->add_option("--sizes", o->sizes, "fleet sizes")->delimiter(',');
  cmd->add_option("--density", o->density_per_km2, "drones per km^2 (constant across sizes)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--steps", o->steps, "timed steps per size")->check(CLI::PositiveNumber);
  cmd->add_option("--policy", o->policy, "Hero checkpoint (fresh net when missing)");
  cmd->add_option("--adversary-policy", o->adversary_policy,
                  "Adversary checkpoint for the interceptors (fresh net when missing)");
  cmd->add_option("--interceptors", o->interceptor_share,
                  "share of the drones that are interceptors, [0, 1)")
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
