// Policy and PPO micro-benchmarks (Google Benchmark):
//   BM_SingleDecision     normalise + batch-1 forward + argmax of the 36 -> 256 -> 128 -> 6 policy,
//                         portable vs AVX2 single-decision kernel
//   BM_PolicyForward1     batch-1 forward only
//   BM_PolicyForwardBatch batched forward (items/s = decisions/s)
//   BM_GreedyBatchKernel  the fleet's batched forward through denseAffine, portable vs AVX2
//   BM_InputGradient      d(out_k)/d(input) for explainability
//   BM_PpoUpdate          one PPO update on 10 episodes x 300 steps (manual time = update only;
//                         env steps and rollout inference excluded), 1 or 2 update threads
//   BM_PpoCollect         rollout cost of 10 x 300 steps with a trivial env (inference + storage)
// Run: policy_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "policy/actor.h"
#include "policy/dense_kernel.h"
#include "policy/mlp.h"
#include "policy/normalizer.h"
#include "training/env.h"
#include "training/ppo.h"

namespace {

using utm::policy::Mlp;

constexpr int kObs = 36;
constexpr int kActions = 6;

std::vector<float> randomObs(int n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::vector<float> v(static_cast<std::size_t>(n));
  for (float& x : v) x = static_cast<float>(static_cast<double>(gen() >> 11) * 0x1.0p-53 * 20 - 10);
  return v;
}

Mlp<float> paperPolicy() {
  return Mlp<float>::orthogonal(utm::policy::paperSizes(kObs, kActions), std::sqrt(2.0), 0.01, 1);
}

utm::policy::Normalizer someNormalizer() {
  utm::policy::Normalizer n(kObs);
  for (int k = 0; k < 100; ++k) n.update(randomObs(kObs, 100 + k));
  n.freeze();
  return n;
}

// Actor::greedy with the single-decision kernel of range(0) (0 portable: Mlp::forward; 1 AVX2 +
// FMA: PackedMlp; skipped where unavailable).
void BM_SingleDecision(benchmark::State& state) {
  const auto kernel = static_cast<utm::policy::DenseKernel>(state.range(0));
  if (!utm::policy::denseKernelAvailable(kernel)) {
    state.SkipWithError("kernel not available on this CPU");
    return;
  }
  utm::policy::Actor actor(paperPolicy(), someNormalizer(), kernel);
  const std::vector<float> obs = randomObs(kObs, 2);
  for (auto _ : state) {
    benchmark::DoNotOptimize(actor.greedy(obs));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(utm::policy::denseKernelName(kernel));
}
BENCHMARK(BM_SingleDecision)->Arg(0)->Arg(1);

void BM_PolicyForward1(benchmark::State& state) {
  const Mlp<float> net = paperPolicy();
  Mlp<float>::Workspace ws;
  const std::vector<float> obs = randomObs(kObs, 3);
  std::vector<float> out(kActions);
  for (auto _ : state) {
    net.forward(obs, out, ws);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PolicyForward1);

void BM_PolicyForwardBatch(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const Mlp<float> net = paperPolicy();
  Mlp<float>::BatchCache cache;
  const std::vector<float> data = randomObs(kObs * batch, 4);
  const Eigen::Map<const Eigen::MatrixXf> obs(data.data(), kObs, batch);
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.forwardBatch(obs, cache).data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_PolicyForwardBatch)->Arg(64)->Arg(1024);

// The fleet's inference path: Actor::greedyBatch (normalise + three denseAffine layers + tanh +
// argmax) with the kernel of range(0) (0 portable, 1 AVX2 + FMA; skipped where unavailable).
void BM_GreedyBatchKernel(benchmark::State& state) {
  const auto kernel = static_cast<utm::policy::DenseKernel>(state.range(0));
  if (!utm::policy::denseKernelAvailable(kernel)) {
    state.SkipWithError("kernel not available on this CPU");
    return;
  }
  const int batch = static_cast<int>(state.range(1));
  utm::policy::Actor actor(paperPolicy(), someNormalizer());
  const std::vector<float> data = randomObs(kObs * batch, 4);
  const Eigen::Map<const Eigen::MatrixXf> obs(data.data(), kObs, batch);
  std::vector<int> actions(static_cast<std::size_t>(batch));
  for (auto _ : state) {
    actor.greedyBatch(obs, actions, kernel);
    benchmark::DoNotOptimize(actions.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
  state.SetLabel(utm::policy::denseKernelName(kernel));
}
BENCHMARK(BM_GreedyBatchKernel)->ArgsProduct({{0, 1}, {1024, 10000}});

void BM_InputGradient(benchmark::State& state) {
  const Mlp<float> net = paperPolicy();
  Mlp<float>::Workspace ws;
  const std::vector<float> obs = randomObs(kObs, 5);
  std::vector<float> w(kActions, 0.0f), grad(kObs);
  w[2] = 1.0f;
  for (auto _ : state) {
    net.inputGradient(obs, w, grad, ws);
    benchmark::DoNotOptimize(grad.data());
  }
}
BENCHMARK(BM_InputGradient);

// Trivial env: 36 pseudo-random features, reward 0.1, cut at 300 steps (never terminates).
class BenchEnv : public utm::training::Env {
 public:
  int obsDim() const override { return kObs; }
  int numActions() const override { return kActions; }
  void reset(std::uint64_t seed, std::span<float> obs) override {
    gen_.seed(seed);
    t_ = 0;
    fill(obs);
  }
  utm::training::StepResult step(int action, std::span<float> obs) override {
    fill(obs);
    ++t_;
    return {action == 1 ? 0.1f : 0.0f, false, t_ >= 300};
  }

 private:
  void fill(std::span<float> obs) {
    for (float& x : obs) x = static_cast<float>(gen_() >> 40) * 0x1.0p-24f;
  }
  std::mt19937_64 gen_;
  int t_ = 0;
};

void BM_PpoUpdate(benchmark::State& state) {
  BenchEnv env;
  utm::training::PpoConfig config;  // paper defaults: 10 episodes per update
  config.update_threads = static_cast<int>(state.range(0));
  utm::training::PpoTrainer trainer({&env}, config);
  double samples = 0;
  for (auto _ : state) {
    double seconds = 0;
    trainer.train(10, {}, [&](const utm::training::UpdateStats& s) {
      seconds = s.seconds;
      samples = s.samples;
    });
    state.SetIterationTime(seconds);
  }
  state.counters["samples"] = samples;
  state.counters["epochs"] = config.update_epochs;
}
BENCHMARK(BM_PpoUpdate)
    ->ArgName("update_threads")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);

void BM_PpoCollect(benchmark::State& state) {
  BenchEnv env;
  utm::training::PpoTrainer trainer({&env}, utm::training::PpoConfig{});
  for (auto _ : state) {
    double update = 0;
    const auto t0 = std::chrono::steady_clock::now();
    trainer.train(10, {}, [&](const utm::training::UpdateStats& s) { update = s.seconds; });
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(total - update);
  }
  state.SetItemsProcessed(state.iterations() * 3000);
}
BENCHMARK(BM_PpoCollect)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
