// Cost of one reference-evader decision (policy/reference_evader.h) by search depth:
//   BM_EvaderDecision/D  the paper's template in cruise, the Adversary 6 m away closing head-on
//                        and the Friend 3 m to the side, depth D plies (D = 1..5)
// Run: reference_evader_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "policy/reference_evader.h"
#include "tests/utm/test_worlds.h"

namespace {

using utm::Vec3;

void BM_EvaderDecision(benchmark::State& bench) {
  const utm::World w = utm::testing::templateWorld();
  utm::SimState s = utm::resetState(w, 1);
  const Vec3 diagonal = Vec3(1, 1, 0).normalized();
  s.pos[0] = Vec3(5, 5, 10.5);
  s.waypoint[0] = 1;
  s.heading[0] = diagonal;
  s.pos[1] = Vec3(5, 8, 10.5);
  s.waypoint[1] = 1;
  s.vel[1] = 7.5 * diagonal;
  s.pos[2] = s.pos[0] + 6.0 * diagonal;
  s.heading[2] = -diagonal;
  utm::policy::ReferenceEvader evader({.depth = static_cast<int>(bench.range(0))});
  utm::Rng rng(1);
  for (auto _ : bench) benchmark::DoNotOptimize(evader.act(w, s, 0, rng));
}
BENCHMARK(BM_EvaderDecision)->DenseRange(1, 5)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
