#include "tools/experiments/fleet_bench.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "policy/dense_kernel.h"
#include "policy/fleet_actor.h"
#include "utm/actions.h"
#include "utm/feature_schema.h"
#include "utm/intruder_observation.h"
#include "utm/rng.h"

namespace utm::experiments {
namespace {

using Clock = std::chrono::steady_clock;

// The checkpoint at `path`, or a fresh orthogonal net with `inputs` inputs when it is missing
// (`source` names which).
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

std::unique_ptr<policy::FleetActor> loadOrFreshFleet(const std::string& path, std::string& source) {
  if (std::filesystem::exists(path)) {
    policy::Checkpoint ck = policy::loadCheckpoint(path);
    if (ck.isSetNetwork()) {
      source = path;
      return std::make_unique<policy::FleetActor>(*ck.set_policy, ck.normalizer);
    }
  }
  source = "fresh orthogonal init (no fleet checkpoint found)";
  policy::SetNetShape shape;
  shape.own_dim = kFleetOwnDim;
  shape.intruder_dim = kFleetIntruderDim;
  shape.max_intruders = IntruderObservationParams{}.max_intruders;
  shape.outputs = kNumActions;
  return std::make_unique<policy::FleetActor>(
      policy::IntruderSetNet<float>::orthogonal(shape, std::sqrt(2.0), 0.01, 1),
      policy::Normalizer(shape.inputDim()));
}

}  // namespace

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

FleetStepTiming timeFleetSteps(const Fleet& f, const policy::Actor& hero,
                               const policy::Actor& adversary, DetectionMode mode, int steps,
                               const policy::FleetActor* fleet_policy, int threads) {
  FleetSim sim(f, 1, mode);
  policy::FleetController c(
      f, fleet_policy ? policy::AvoidanceMode::kFleet : policy::AvoidanceMode::kHero,
      std::make_unique<policy::Actor>(hero), {}, policy::InterceptorMode::kPolicy,
      std::make_unique<policy::Actor>(adversary), {},
      fleet_policy ? std::make_unique<policy::FleetActor>(*fleet_policy) : nullptr);
  sim.setThreads(threads);
  c.setThreads(threads);
  std::vector<int> actions(f.size(), static_cast<int>(Action::kForwardLevel));
  for (int k = 0; k < 3; ++k) {  // warm-up: velocities set, buffers sized
    sim.sense();
    c.decide(sim, actions);
    sim.advance(actions);
  }
  FleetStepTiming t;
  for (int k = 0; k < steps; ++k) {
    sim.sense();  // a no-op here: advance() already detected the state it left
    const auto t1 = Clock::now();
    c.decide(sim, actions);
    const auto t2 = Clock::now();
    sim.advance(actions);
    const auto t3 = Clock::now();
    t.decide_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
    t.advance_ms += std::chrono::duration<double, std::milli>(t3 - t2).count();
    t.candidates += sim.detector().stats().candidates;
    t.encounters += sim.encounters().size();
  }
  t.decide_ms /= steps;
  t.advance_ms /= steps;
  t.step_ms = t.decide_ms + t.advance_ms;
  t.candidates /= steps;
  t.encounters /= steps;
  return t;
}

FleetBenchResult runFleetBench(const FleetBenchConfig& o,
                               const std::function<void(const FleetBenchResult&)>& on_row) {
  if (!(o.interceptor_share >= 0.0 && o.interceptor_share < 1.0)) {
    throw std::invalid_argument("--interceptors must be in [0, 1)");
  }
  if (o.threads < 1) throw std::invalid_argument("--threads must be >= 1");
  FleetBenchResult res;
  const auto hero = loadOrFresh(o.policy, kHeroObsDim, res.policy_source);
  const auto adversary = loadOrFresh(o.adversary_policy, kAdversaryObsDim, res.adversary_source);
  const auto fleet_policy = loadOrFreshFleet(o.fleet_policy, res.fleet_source);
  res.dense_kernel = policy::denseKernelName(policy::bestDenseKernel());
  for (const int n : o.sizes) {
    const Fleet f = syntheticFleet(n, o.density_per_km2, o.interceptor_share, 42);
    FleetBenchRow row;
    row.drones = n;
    for (const FlightKind k : f.kind) row.interceptors += k == FlightKind::kInterceptor;
    row.grid = timeFleetSteps(f, *hero, *adversary, DetectionMode::kGrid, o.steps);
    row.brute = timeFleetSteps(f, *hero, *adversary, DetectionMode::kBruteForce,
                               n >= 10000 ? o.bruteforce_steps : o.steps);
    row.fleet = timeFleetSteps(f, *hero, *adversary, DetectionMode::kGrid, o.steps,
                               fleet_policy.get(), o.threads);
    res.rows.push_back(row);
    if (on_row) on_row(res);
  }
  return res;
}

}  // namespace utm::experiments
