// IntruderSetNet micro-benchmarks (Google Benchmark), fleet sizes: own 20 + K = 8 slots x 15
// features, embed 64, attention 32, trunk {256, 128}, 6 logits; about half the slots valid.
//   BM_SetNetForward   forwardBatch at B drones (items/s = decisions/s)
//   BM_SetNetBackward  backward of that batch (parameter and input gradients)
// Run: intruder_set_net_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "policy/intruder_set_net.h"

namespace {

using Net = utm::policy::IntruderSetNet<float>;

const utm::policy::SetNetShape kShape{20, 15, 8, 64, 32, {256, 128}, 6};

struct Batch {
  Eigen::MatrixXf in;
  Eigen::MatrixXf mask;
};

Batch randomBatch(int drones) {
  std::mt19937_64 gen(1);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  Batch b{Eigen::MatrixXf(kShape.inputDim(), drones),
          Eigen::MatrixXf(kShape.max_intruders, drones)};
  for (Eigen::Index i = 0; i < b.in.size(); ++i) b.in.data()[i] = normal(gen);
  for (Eigen::Index i = 0; i < b.mask.size(); ++i) b.mask.data()[i] = (gen() & 1) ? 1.0f : 0.0f;
  return b;
}

void BM_SetNetForward(benchmark::State& state) {
  const Net net = Net::orthogonal(kShape, std::sqrt(2.0), 0.01, 1);
  const Batch b = randomBatch(static_cast<int>(state.range(0)));
  Net::BatchCache cache;
  for (auto _ : state) benchmark::DoNotOptimize(net.forwardBatch(b.in, b.mask, cache).data());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SetNetForward)->Arg(1)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_SetNetBackward(benchmark::State& state) {
  const Net net = Net::orthogonal(kShape, std::sqrt(2.0), 0.01, 1);
  const Batch b = randomBatch(static_cast<int>(state.range(0)));
  Net::BatchCache cache;
  const Eigen::MatrixXf grad_out = Eigen::MatrixXf::Ones(kShape.outputs, b.in.cols());
  std::vector<float> grad(net.numParams());
  Eigen::MatrixXf grad_in;
  net.forwardBatch(b.in, b.mask, cache);
  for (auto _ : state) {
    net.backward(cache, grad_out, grad, &grad_in);
    benchmark::DoNotOptimize(grad.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SetNetBackward)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
