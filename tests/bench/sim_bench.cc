// Benchmarks of the simulator core for the three-agent template scenario (issue 2):
//   StepWithObservations   one utm::step() of Hero + Friend + Adversary with scripted actions
//                          (replayed from a recorded route-follower / pursuit episode) plus
//                          building the 36-D Hero and 18-D Adversary observations
//   ScriptedStep           the same, with the scripted controllers deciding every step
//   ClearanceSectors       one ClearanceMap::sectors() query (six rays) at Hero positions
// Each runs on the stock phase 2 scenario (open airspace) and on the stock "buildings" scenario
// (OMPL routes around a tower block and a round tower) with the phase 2 adversary added.
//
// Run: build-X/tests/sim_bench --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <array>
#include <string>
#include <vector>

#include "policy/episode_runner.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/observation.h"
#include "utm/step.h"

namespace {

using utm::SimState;
using utm::Vec3;
using utm::World;

World stockWorld(const std::string& name) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  return utm::scenario::buildWorld(utm::scenario::loadScenario(file), file);
}

// arg 0: phase 2 (no buildings); arg 1: buildings + the phase 2 adversary.
const World& world(int which) {
  static const World open = stockWorld("phase2");
  static const World buildings = [] {
    World w = stockWorld("buildings");
    utm::AgentSpec adv;
    adv.id = "adversary";
    adv.role = utm::Role::kAdversary;
    adv.start = Vec3(20, 0, 10);
    adv.goal = adv.start;
    w.adversary = w.size();
    w.agents.push_back(adv);
    return w;
  }();
  return which == 0 ? open : buildings;
}

// One recorded episode: the action of every drone at every step, plus the visited states.
struct Recording {
  std::vector<std::vector<int>> actions;
  std::vector<SimState> states;
};

const Recording& recording(int which) {
  static Recording rec[2];
  Recording& r = rec[which];
  if (r.actions.empty()) {
    const World& w = world(which);
    utm::policy::RouteFollower follower;
    utm::policy::PursuitInterceptor pursuit;
    SimState s = utm::resetState(w, 1);
    while (s.outcome == utm::EpisodeStatus::kRunning) {
      std::vector<int> a(w.size(), 0);
      utm::Rng rng(1);
      for (int i = 0; i < w.size(); ++i) {
        if (!s.flying(i)) continue;
        utm::policy::Controller& c = w.agents[i].role == utm::Role::kAdversary
                                         ? static_cast<utm::policy::Controller&>(pursuit)
                                         : static_cast<utm::policy::Controller&>(follower);
        a[i] = c.act(w, s, i, rng);
      }
      r.states.push_back(s);
      r.actions.push_back(a);
      utm::step(w, s, a);
    }
  }
  return r;
}

void StepWithObservations(benchmark::State& bs) {
  const int which = static_cast<int>(bs.range(0));
  const World& w = world(which);
  const Recording& rec = recording(which);
  std::array<float, utm::kHeroObsDim> hero_obs;
  std::array<float, utm::kAdversaryObsDim> adv_obs;
  SimState s = utm::resetState(w, 1);
  std::size_t k = 0;
  for (auto _ : bs) {
    if (k == rec.actions.size()) {
      bs.PauseTiming();
      s = utm::resetState(w, 1);
      k = 0;
      bs.ResumeTiming();
    }
    utm::step(w, s, rec.actions[k++]);
    utm::buildHeroObservation(w, s, w.hero, hero_obs);
    utm::buildAdversaryObservation(w, s, w.adversary, w.hero, adv_obs);
    benchmark::DoNotOptimize(hero_obs.data());
    benchmark::DoNotOptimize(adv_obs.data());
  }
  bs.SetItemsProcessed(bs.iterations());
  bs.counters["episode_steps"] = static_cast<double>(rec.actions.size());
  bs.SetLabel(which == 0 ? "phase2 (open airspace)" : "buildings + adversary");
}
BENCHMARK(StepWithObservations)->Arg(0)->Arg(1);

void ScriptedStep(benchmark::State& bs) {
  const int which = static_cast<int>(bs.range(0));
  const World& w = world(which);
  utm::policy::RouteFollower follower;
  utm::policy::PursuitInterceptor pursuit;
  std::array<float, utm::kHeroObsDim> hero_obs;
  std::array<float, utm::kAdversaryObsDim> adv_obs;
  std::vector<int> actions(w.size(), 0);
  utm::Rng rng(1);
  SimState s = utm::resetState(w, 1);
  for (auto _ : bs) {
    if (s.outcome != utm::EpisodeStatus::kRunning) {
      bs.PauseTiming();
      s = utm::resetState(w, 1);
      bs.ResumeTiming();
    }
    for (int i = 0; i < w.size(); ++i) {
      if (!s.flying(i)) continue;
      actions[i] = w.agents[i].role == utm::Role::kAdversary ? pursuit.act(w, s, i, rng)
                                                             : follower.act(w, s, i, rng);
    }
    utm::step(w, s, actions);
    utm::buildHeroObservation(w, s, w.hero, hero_obs);
    utm::buildAdversaryObservation(w, s, w.adversary, w.hero, adv_obs);
    benchmark::DoNotOptimize(hero_obs.data());
    benchmark::DoNotOptimize(adv_obs.data());
  }
  bs.SetItemsProcessed(bs.iterations());
  bs.SetLabel(which == 0 ? "phase2 (open airspace)" : "buildings + adversary");
}
BENCHMARK(ScriptedStep)->Arg(0)->Arg(1);

void ClearanceSectors(benchmark::State& bs) {
  const int which = static_cast<int>(bs.range(0));
  const World& w = world(which);
  const Recording& rec = recording(which);
  std::vector<std::pair<Vec3, Vec3>> queries;
  for (const SimState& s : rec.states) queries.emplace_back(s.pos[w.hero], s.heading[w.hero]);
  std::size_t k = 0;
  for (auto _ : bs) {
    const auto& [p, h] = queries[k];
    if (++k == queries.size()) k = 0;
    auto cl = w.clearance->sectors(p, h, w.sensors.lidar_range);
    benchmark::DoNotOptimize(cl.data());
  }
  bs.SetItemsProcessed(bs.iterations());
  bs.counters["positions"] = static_cast<double>(queries.size());
  bs.SetLabel(which == 0 ? "phase2 (open airspace)" : "buildings");
}
BENCHMARK(ClearanceSectors)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
