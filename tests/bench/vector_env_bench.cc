// Throughput of training::VectorEnv (issue 10 item 8: >= 1,000,000 agent-steps/s on one core,
// no policy): N three-agent environments of the stock Scenario 1 World (scenarios/stock/
// scenario1.pbtxt: Hero, Friend, Adversary; GPS noise, start jitter, 300-step limit) stepped
// together with uniformly random actions from a counter-based generator (utm::deriveSeed over a
// running counter, drawn inside the timed loop), all N Hero observations and rewards included,
// finished environments reset automatically. agent_steps counts the drones that were flying at
// the start of each step (VectorEnv::step's return), env_steps the environment steps.
//
// Run: build/tests/vector_env_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "training/vector_env.h"
#include "utm/actions.h"

namespace {

std::shared_ptr<const utm::World> scenario1() {
  static const std::shared_ptr<const utm::World> world = [] {
    const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/scenario1.pbtxt";
    return std::make_shared<const utm::World>(
        utm::scenario::buildWorld(utm::scenario::loadScenario(file), file));
  }();
  return world;
}

void VectorEnvStep(benchmark::State& bs) {
  utm::training::VectorEnvConfig cfg;
  cfg.num_envs = static_cast<int>(bs.range(0));
  cfg.phase = utm::training::Phase::kScenario1;
  utm::training::VectorEnv batch(scenario1(), cfg);
  std::vector<int> actions(static_cast<std::size_t>(cfg.num_envs) * batch.actionsPerEnv());
  std::uint64_t counter = 0;
  std::int64_t agent_steps = 0;
  for (auto _ : bs) {
    for (int& a : actions) a = static_cast<int>(utm::deriveSeed(17, counter++) % utm::kNumActions);
    agent_steps += batch.step(actions);
    benchmark::DoNotOptimize(batch.observations().data());
    benchmark::DoNotOptimize(batch.rewards().data());
  }
  bs.SetItemsProcessed(agent_steps);
  bs.counters["agent_steps/s"] =
      benchmark::Counter(static_cast<double>(agent_steps), benchmark::Counter::kIsRate);
  bs.counters["env_steps/s"] = benchmark::Counter(
      static_cast<double>(bs.iterations()) * cfg.num_envs, benchmark::Counter::kIsRate);
}
BENCHMARK(VectorEnvStep)->ArgName("envs")->Arg(1)->Arg(64)->Arg(1024);

}  // namespace

BENCHMARK_MAIN();
