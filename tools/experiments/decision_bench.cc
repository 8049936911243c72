#include "tools/experiments/decision_bench.h"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "policy/checkpoint.h"
#include "policy/dense_kernel.h"
#include "policy/episode_runner.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/feature_schema.h"
#include "utm/observation.h"

namespace utm::experiments {
namespace {

void checkConfig(const DecisionBenchConfig& config) {
  if (config.trials < 2 || config.warmup < 0 || config.batch < 1) {
    throw std::invalid_argument(fmt::format("decision bench: trials {}, warmup {}, batch {}",
                                            config.trials, config.warmup, config.batch));
  }
}

}  // namespace

std::vector<std::vector<float>> recordHeroObservations(const std::string& scenario_file) {
  const scenario::Scenario s = scenario::loadScenario(scenario_file);
  const World world = scenario::buildWorld(s, scenario_file);
  policy::RouteFollower follower;
  policy::PursuitInterceptor pursuit;
  std::vector<policy::Controller*> controllers;
  for (const AgentSpec& a : world.agents) {
    controllers.push_back(a.role == Role::kAdversary ? static_cast<policy::Controller*>(&pursuit)
                                                     : &follower);
  }
  std::vector<std::vector<float>> out;
  policy::runEpisode(world, controllers, world.seed, [&](const SimState& st) {
    if (!st.flying(world.hero)) return;
    std::vector<float> obs(kHeroObsDim);
    buildHeroObservation(world, st, world.hero, obs);
    out.push_back(std::move(obs));
  });
  return out;
}

DecisionTiming timeDecisions(policy::Actor& actor,
                             const std::vector<std::vector<float>>& observations,
                             const DecisionBenchConfig& config) {
  checkConfig(config);
  if (observations.empty()) throw std::invalid_argument("decision bench: no observations");
  DecisionTiming t;
  volatile int sink = 0;  // keeps the decisions observable
  t.single = xai::measureLatency(
      [&](int i) { sink = actor.greedy(observations[i % observations.size()]); }, config.warmup,
      config.trials);

  Eigen::MatrixXf batch(actor.obsDim(), config.batch);
  for (int c = 0; c < config.batch; ++c) {
    const auto& v = observations[c % observations.size()];
    for (int r = 0; r < actor.obsDim(); ++r) batch(r, c) = v[r];
  }
  std::vector<int> actions(config.batch);
  actor.greedyBatch(batch, actions);  // warm-up
  constexpr int kReps = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kReps; ++k) actor.greedyBatch(batch, actions);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.batch_decisions_per_s = kReps * config.batch / s;
  return t;
}

DecisionBenchResult runDecisionBench(const DecisionBenchConfig& config) {
  struct Setting {
    const char* key;
    const char* scenario;
    const char* policy;
    double paper_mean_us, paper_std_us, paper_rate_hz;
  };
  constexpr Setting kSettings[] = {
      {"scenario1", "scenario1", "paper/hero_scenario1", 64, 46, 15732},
      {"scenario2", "scenario2", "paper/hero_scenario2", 56, 14, 17951}};
  checkConfig(config);
  DecisionBenchResult res;
  res.dense_kernel = policy::denseKernelName(policy::bestDenseKernel());
  for (const Setting& s : kSettings) {
    std::vector<std::vector<float>> obs;
    policy::Checkpoint ck;
    try {
      obs = recordHeroObservations(fmt::format("{}/{}.pbtxt", config.scenario_dir, s.scenario));
      ck = policy::loadCheckpoint(fmt::format("{}/{}.ckpt", config.policy_dir, s.policy));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}: {}", s.key, e.what()));
    }
    policy::Actor actor(ck.policy, ck.normalizer);
    DecisionBenchRow row;
    row.key = s.key;
    row.timing = timeDecisions(actor, obs, config);
    row.paper_mean_us = s.paper_mean_us;
    row.paper_std_us = s.paper_std_us;
    row.paper_rate_hz = s.paper_rate_hz;
    if (config.torch) {
      row.torch = runTorchAnchor(actor, obs, config.warmup, config.trials, config.torch_script);
      if (row.torch.available) {
        row.torch_speedup = row.torch.single.mean_us / row.timing.single.mean_us;
      }
    }
    res.rows.push_back(std::move(row));
  }
  return res;
}

}  // namespace utm::experiments
