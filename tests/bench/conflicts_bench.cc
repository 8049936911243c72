// Conflict-detection scaling benchmark: one ConflictDetector::Detect call (grid vs brute force)
// at 100, 1,000 and 10,000 drones at constant traffic density.
//
// Traffic: a straight corridor 400 m wide (y) with a 40 m altitude band (z in [30, 70] m) whose
// length grows with the fleet, 40 m of corridor per drone, i.e. one drone per 640,000 m^3
// (1.5625 drones per million m^3; mean spacing ~86 m). Positions are uniform in the corridor;
// half the drones fly east, half west (bidirectional corridor) at 7.5 m/s horizontal with a
// heading spread of +-30 deg and a vertical speed uniform in [-1, 1] m/s. Default
// ConflictParams (R 10 m, H 5 m, look-ahead 10 s), so the candidate reach is ~162 m.
//
// After the Google Benchmark table the program prints a summary: CPU ms per step, ns per drone
// and the brute-force / grid ratio per fleet size, plus heap allocations per step (this binary
// replaces global operator new to count them; 0 after warm-up is the requirement).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "utm/conflict_detector.h"

namespace {

std::atomic<std::int64_t> g_allocations{0};

}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr double kCorridorWidthM = 400.0;
constexpr double kBandLoM = 30.0;
constexpr double kBandHiM = 70.0;
constexpr double kLengthPerDroneM = 40.0;
constexpr double kSpeedMps = 7.5;

struct Traffic {
  std::vector<utm::Vec3> positions, velocities;
  std::vector<std::uint8_t> active;
};

Traffic MakeTraffic(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double length = kLengthPerDroneM * static_cast<double>(n);
  std::uniform_real_distribution<double> ux(0.0, length), uy(0.0, kCorridorWidthM),
      uz(kBandLoM, kBandHiM), heading(-M_PI / 6, M_PI / 6), climb(-1.0, 1.0);
  Traffic t;
  t.positions.resize(n);
  t.velocities.resize(n);
  t.active.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    t.positions[i] = utm::Vec3(ux(rng), uy(rng), uz(rng));
    const double h = heading(rng) + (i % 2 == 0 ? 0.0 : M_PI);
    t.velocities[i] = utm::Vec3(kSpeedMps * std::cos(h), kSpeedMps * std::sin(h), climb(rng));
  }
  return t;
}

std::map<std::string, double> g_allocs_per_step;

void RunDetect(benchmark::State& state, utm::DetectionMode mode, const char* tag) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Traffic t = MakeTraffic(n, 2026);
  utm::ConflictDetector detector({}, mode);
  detector.Detect(t.positions, t.velocities, t.active);  // warm-up: buffers reach their size
  const std::int64_t allocs_before = g_allocations.load();
  std::int64_t steps = 0;
  for (auto _ : state) {
    auto e = detector.Detect(t.positions, t.velocities, t.active);
    benchmark::DoNotOptimize(e.data());
    ++steps;
  }
  const double allocs =
      static_cast<double>(g_allocations.load() - allocs_before) / static_cast<double>(steps);
  g_allocs_per_step[std::string(tag) + "/" + std::to_string(n)] = allocs;
  std::size_t conflicts = 0, loss = 0;
  for (const utm::PairEncounter& e : detector.encounters()) {
    conflicts += e.conflict();
    loss += e.loss();
  }
  state.counters["ns_per_drone"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.counters["cand_per_drone"] =
      static_cast<double>(detector.stats().candidates) / static_cast<double>(n);
  state.counters["conflicts"] = static_cast<double>(conflicts);
  state.counters["los"] = static_cast<double>(loss);
  state.counters["reach_m"] = detector.stats().reach_m;
  state.counters["allocs_per_step"] = allocs;
}

void BM_Grid(benchmark::State& state) { RunDetect(state, utm::DetectionMode::kGrid, "grid"); }
void BM_BruteForce(benchmark::State& state) {
  RunDetect(state, utm::DetectionMode::kBruteForce, "brute");
}

BENCHMARK(BM_Grid)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForce)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// Console output plus a record of every run's CPU time per iteration [ms]. CPU time, not wall
// time, because the machine may be shared: single-threaded, CPU time is the work done (on an
// idle machine the two agree).
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& reports) override {
    for (const Run& r : reports) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const std::string name = r.benchmark_name();
      const auto slash = name.find('/');
      if (slash == std::string::npos) continue;
      const double ms = r.GetAdjustedRealTime() *
                        benchmark::GetTimeUnitMultiplier(benchmark::kMillisecond) /
                        benchmark::GetTimeUnitMultiplier(r.time_unit);
      times_[name.substr(0, slash)][std::stol(name.substr(slash + 1))] = ms;
    }
    ConsoleReporter::ReportRuns(reports);
  }

  void PrintSummary() const {
    const auto grid = times_.find("BM_Grid");
    const auto brute = times_.find("BM_BruteForce");
    if (grid == times_.end()) return;
    std::printf("\nconflict detection per step (single thread, CPU time)\n");
    std::printf("%8s %12s %14s %14s %10s %12s\n", "drones", "grid_ms", "grid_ns/drone", "brute_ms",
                "ratio", "grid_allocs");
    for (const auto& [n, ms] : grid->second) {
      double bms = NAN;
      if (brute != times_.end()) {
        const auto it = brute->second.find(n);
        if (it != brute->second.end()) bms = it->second;
      }
      const auto a = g_allocs_per_step.find("grid/" + std::to_string(n));
      std::printf("%8ld %12.4f %14.1f %14.4f %10.1f %12.2f\n", n, ms,
                  ms * 1e6 / static_cast<double>(n), bms, bms / ms,
                  a == g_allocs_per_step.end() ? NAN : a->second);
    }
    const auto g1k = grid->second.find(1000), g10k = grid->second.find(10000);
    if (g1k != grid->second.end() && g10k != grid->second.end()) {
      std::printf("per-drone cost 10,000 / 1,000: %.2f\n", g10k->second / g1k->second / 10.0);
    }
  }

 private:
  std::map<std::string, std::map<long, double>> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintSummary();
  benchmark::Shutdown();
  return 0;
}
