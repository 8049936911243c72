#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "policy/actor.h"
#include "policy/checkpoint.h"
#include "policy/dense_kernel.h"
#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tools/commands.h"
#include "utm/feature_schema.h"
#include "utm/observation.h"

namespace utm::tools {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchOptions {
  bool json = false;
  bool fleet = false;
  int trials = 1000;
  int warmup = 100;
  int batch = 1024;
  std::string scenario_dir = "scenarios/stock";
  std::string policy_dir = "policy";
};

struct Latency {
  double mean_us = 0, std_us = 0, min_us = 0, rate_hz = 0, batch_decisions_per_s = 0;
};

/// Hero observations of real states: one recorded per step of a scripted episode.
std::vector<std::vector<float>> recordObservations(const std::string& scenario_file) {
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

Latency measure(policy::Actor& actor, const std::vector<std::vector<float>>& obs,
                const BenchOptions& o) {
  int sink = 0;
  for (int i = 0; i < o.warmup; ++i) sink += actor.greedy(obs[i % obs.size()]);
  std::vector<double> us(o.trials);
  for (int i = 0; i < o.trials; ++i) {
    const auto t0 = Clock::now();
    sink += actor.greedy(obs[i % obs.size()]);
    us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }
  Latency l;
  double sum = 0, sum2 = 0;
  l.min_us = us[0];
  for (double v : us) {
    sum += v;
    l.min_us = std::min(l.min_us, v);
  }
  l.mean_us = sum / o.trials;
  for (double v : us) sum2 += (v - l.mean_us) * (v - l.mean_us);
  l.std_us = std::sqrt(sum2 / std::max(1, o.trials - 1));
  l.rate_hz = 1e6 / l.mean_us;

  Eigen::MatrixXf batch(actor.obsDim(), o.batch);
  for (int c = 0; c < o.batch; ++c) {
    const auto& v = obs[c % obs.size()];
    for (int r = 0; r < actor.obsDim(); ++r) batch(r, c) = v[r];
  }
  std::vector<int> actions(o.batch);
  actor.greedyBatch(batch, actions);  // warm-up
  const int reps = 20;
  const auto t0 = Clock::now();
  for (int k = 0; k < reps; ++k) actor.greedyBatch(batch, actions);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  l.batch_decisions_per_s = reps * o.batch / s;
  if (sink == -1) std::cerr << "";  // keep the decisions observable
  return l;
}

int runBench(const BenchOptions& o) {
  struct Item {
    const char* key;
    const char* scenario;
    const char* policy;
    double paper_mean_ms, paper_std_ms, paper_rate_hz;
  };
  const Item items[] = {{"scenario1", "scenario1", "hero_scenario1", 0.064, 0.046, 15732},
                        {"scenario2", "scenario2", "hero_scenario2", 0.056, 0.014, 17951}};
  nlohmann::ordered_json out;
  out["trials"] = o.trials;
  out["warmup"] = o.warmup;
  out["batch"] = o.batch;
  out["dense_kernel"] = policy::denseKernelName(policy::bestDenseKernel());
  std::vector<Latency> results;
  for (const Item& it : items) {
    try {
      const auto obs = recordObservations(fmt::format("{}/{}.pbtxt", o.scenario_dir, it.scenario));
      const policy::Checkpoint ck =
          policy::loadCheckpoint(fmt::format("{}/{}.ckpt", o.policy_dir, it.policy));
      policy::Actor actor(ck.policy, ck.normalizer);
      results.push_back(measure(actor, obs, o));
    } catch (const std::exception& e) {
      std::cerr << "utm bench: " << it.key << ": " << e.what() << "\n";
      return kExitFailure;
    }
    const Latency& l = results.back();
    out[it.key] = {{"mean_us", l.mean_us},
                   {"std_us", l.std_us},
                   {"min_us", l.min_us},
                   {"decision_rate_hz", l.rate_hz},
                   {"batch_decisions_per_s", l.batch_decisions_per_s},
                   {"paper_mean_us", it.paper_mean_ms * 1000},
                   {"paper_std_us", it.paper_std_ms * 1000},
                   {"paper_decision_rate_hz", it.paper_rate_hz}};
  }
  if (o.json) {
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "Table II: single-decision latency ({} timed decisions after {} warm-up, batch-1 greedy "
      "normalise + MLP + argmax)\n",
      o.trials, o.warmup);
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "", "Scenario 1", "Scenario 2");
  std::cout << fmt::format(
      "{:<28} {:>22} {:>22}\n", "mean latency (ours)",
      fmt::format("{:.2f} ± {:.2f} µs", results[0].mean_us, results[0].std_us),
      fmt::format("{:.2f} ± {:.2f} µs", results[1].mean_us, results[1].std_us));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "mean latency (paper)", "64 ± 46 µs",
                           "56 ± 14 µs");
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "max decision rate (ours)",
                           fmt::format("{:.0f} Hz", results[0].rate_hz),
                           fmt::format("{:.0f} Hz", results[1].rate_hz));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "max decision rate (paper)", "15,732 Hz",
                           "17,951 Hz");
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n",
                           fmt::format("batch {} throughput ({})", o.batch,
                                       policy::denseKernelName(policy::bestDenseKernel())),
                           fmt::format("{:.3g} dec/s", results[0].batch_decisions_per_s),
                           fmt::format("{:.3g} dec/s", results[1].batch_decisions_per_s));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "real-time capable (>= 10 Hz)",
                           results[0].rate_hz >= 10 ? "yes" : "no",
                           results[1].rate_hz >= 10 ? "yes" : "no");
  return kExitOk;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd =
      app.add_subcommand("bench", "Table II: policy decision latency and batched throughput");
  cmd->add_flag("--json", o->json, "Print JSON (scenario1.mean_us, scenario1.std_us, ...)");
  cmd->add_flag("--fleet", o->fleet,
                "Fleet step benchmark instead: 100/1,000/10,000 drones, spatial index vs "
                "brute force (JSON: fleet.<N>.step_ms, fleet.<N>.bruteforce_step_ms)");
  cmd->add_option("--trials", o->trials, "Timed decisions per policy")->capture_default_str();
  cmd->add_option("--warmup", o->warmup, "Untimed warm-up decisions")->capture_default_str();
  cmd->add_option("--batch", o->batch, "Batch size of the throughput test")->capture_default_str();
  cmd->add_option("--scenario-dir", o->scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", o->policy_dir, "Folder of the trained checkpoints")
      ->capture_default_str();
  cmd->callback([o, &exit_code] {
    if (o->fleet) {
      exit_code = runFleetBenchDefault(o->json);
      return;
    }
    if (o->trials < 2 || o->warmup < 0 || o->batch < 1) {
      std::cerr << "utm bench: need --trials >= 2, --warmup >= 0, --batch >= 1\n";
      exit_code = kExitBadInput;
      return;
    }
    exit_code = runBench(*o);
  });
}

}  // namespace utm::tools
