#include "utm/conflict_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "utm/separation_metrics.h"

namespace utm {
namespace {

namespace ef = encounter_flag;

void ExpectSameEncounter(const PairEncounter& a, const PairEncounter& b) {
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.horizontal_m, b.horizontal_m);
  EXPECT_EQ(a.vertical_m, b.vertical_m);
  EXPECT_EQ(a.t_cpa_s, b.t_cpa_s);
  EXPECT_EQ(a.d_cpa_horizontal_m, b.d_cpa_horizontal_m);
  EXPECT_EQ(a.d_cpa_vertical_m, b.d_cpa_vertical_m);
  EXPECT_EQ(a.t_in_s, b.t_in_s);
  EXPECT_EQ(a.t_out_s, b.t_out_s);
  EXPECT_EQ(a.severity, b.severity);
}

void ExpectSameMetrics(const RunMetrics& a, const RunMetrics& b) {
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.nmac_events, b.nmac_events);
  EXPECT_EQ(a.loss_events, b.loss_events);
  EXPECT_EQ(a.conflicts, b.conflicts);
  EXPECT_EQ(a.los_pair_time_s, b.los_pair_time_s);
  EXPECT_EQ(a.los_flight_time_s, b.los_flight_time_s);
  EXPECT_EQ(a.max_severity, b.max_severity);
  EXPECT_EQ(a.mean_severity, b.mean_severity);
  EXPECT_EQ(a.intrusion_prevention_rate, b.intrusion_prevention_rate);
}

struct Fleet {
  std::vector<Vec3> p, v;
  std::vector<std::uint8_t> active;
};

// Random traffic in a box; `cluster` puts most drones into a few 20 m wide knots.
Fleet RandomFleet(std::size_t n, std::uint64_t seed, bool cluster) {
  std::mt19937_64 rng(seed);
  const double side = 60.0 * std::cbrt(static_cast<double>(n));
  std::uniform_real_distribution<double> u(0, side), h(30, 90), s(-8, 8), w(-2, 2);
  std::normal_distribution<double> g(0, 6);
  std::bernoulli_distribution off(0.1);
  Fleet f;
  f.p.resize(n);
  f.v.resize(n);
  f.active.resize(n);
  const Vec3 knots[3] = {Vec3(u(rng), u(rng), 60), Vec3(u(rng), u(rng), 50),
                         Vec3(u(rng), u(rng), 70)};
  for (std::size_t i = 0; i < n; ++i) {
    f.p[i] = cluster && i % 5 != 0 ? knots[i % 3] + Vec3(g(rng), g(rng), g(rng) / 3)
                                   : Vec3(u(rng), u(rng), h(rng));
    f.v[i] = Vec3(s(rng), s(rng), w(rng));
    f.active[i] = off(rng) ? 0 : 1;
  }
  return f;
}

// All pairs, no candidate pre-filter: the definition both detector modes must reproduce.
std::vector<PairEncounter> Reference(const ConflictParams& params, const Fleet& f) {
  std::vector<PairEncounter> out;
  for (std::size_t i = 0; i < f.p.size(); ++i) {
    if (!f.active[i]) continue;
    for (std::size_t j = i + 1; j < f.p.size(); ++j) {
      if (!f.active[j]) continue;
      PairEncounter e = EvaluatePair(params, f.p[i], f.v[i], f.p[j], f.v[j]);
      if (e.flags == 0) continue;
      e.i = static_cast<std::int32_t>(i);
      e.j = static_cast<std::int32_t>(j);
      out.push_back(e);
    }
  }
  return out;
}

TEST(ConflictParamsTest, RejectsInvalidValuesNamingTheField) {
  ConflictParams p;
  EXPECT_NO_THROW(p.Validate());
  p.protected_radius_m = 3.0;  // smaller than the NMAC radius
  try {
    p.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("protected_radius_m"), std::string::npos) << e.what();
  }
  p = ConflictParams{};
  p.lookahead_s = -1.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = ConflictParams{};
  p.collision_radius_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ConflictDetector{p}, std::invalid_argument);
}

TEST(EvaluatePairTest, HeadOnAtKnownSpeeds) {
  const ConflictParams params;  // R = 10 m, H = 5 m, look-ahead 10 s
  // 100 m apart, 7.5 m/s each, closing at 15 m/s on the same line.
  const PairEncounter e =
      EvaluatePair(params, Vec3(0, 0, 50), Vec3(7.5, 0, 0), Vec3(100, 0, 50), Vec3(-7.5, 0, 0));
  EXPECT_EQ(e.flags, ef::kConflict);
  EXPECT_NEAR(e.t_cpa_s, 100.0 / 15.0, 1e-12);
  EXPECT_NEAR(e.d_cpa_horizontal_m, 0.0, 1e-12);
  EXPECT_NEAR(e.d_cpa_vertical_m, 0.0, 1e-12);
  EXPECT_NEAR(e.t_in_s, 90.0 / 15.0, 1e-12);  // horizontal distance reaches 10 m
  EXPECT_NEAR(e.t_out_s, 110.0 / 15.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.distance_m, 100.0);
  EXPECT_EQ(e.severity, 0.0);

  // Same geometry with a 5 s look-ahead: LoS starts at 6 s, beyond it.
  ConflictParams short_look;
  short_look.lookahead_s = 5.0;
  EXPECT_EQ(
      EvaluatePair(short_look, Vec3(0, 0, 50), Vec3(7.5, 0, 0), Vec3(100, 0, 50), Vec3(-7.5, 0, 0))
          .flags,
      0);
}

TEST(EvaluatePairTest, CrossingWithLateralMissDistance) {
  const ConflictParams params;
  // B crosses A's path at right angles, 2 m higher: relative position (30, -36), relative
  // velocity (-5, 5) -> t_cpa = (150 + 180) / 50 = 6.6 s, miss distance 3 sqrt(2) m.
  const PairEncounter e =
      EvaluatePair(params, Vec3(0, 0, 20), Vec3(5, 0, 0), Vec3(30, -36, 22), Vec3(0, 5, 0));
  EXPECT_NEAR(e.t_cpa_s, (30.0 * 5 + 36.0 * 5) / 50.0, 1e-12);
  const double cx = 30 - 5 * e.t_cpa_s, cy = -36 + 5 * e.t_cpa_s;
  EXPECT_NEAR(e.d_cpa_horizontal_m, std::hypot(cx, cy), 1e-12);  // 3 * sqrt(2) = 4.24 m
  EXPECT_NEAR(e.d_cpa_vertical_m, 2.0, 1e-12);
  EXPECT_TRUE(e.conflict());
  EXPECT_FALSE(e.loss());
}

TEST(EvaluatePairTest, VerticalOffsetDecidesConflict) {
  const ConflictParams params;  // H = 5 m
  const Vec3 a(0, 0, 50), va(7.5, 0, 0), vb(-7.5, 0, 0);
  // 6 m above: passes overhead outside the protected zone: no conflict, and no LoS at the pass.
  EXPECT_EQ(EvaluatePair(params, a, va, Vec3(100, 0, 56), vb).flags, 0);
  EXPECT_EQ(EvaluatePair(params, a, va, Vec3(0.2, 0, 56), vb).flags, 0);
  // 4 m above: conflict now, LoS (not NMAC: 4 m > 2 m half-height) at the pass.
  EXPECT_EQ(EvaluatePair(params, a, va, Vec3(100, 0, 54), vb).flags, ef::kConflict);
  const PairEncounter pass = EvaluatePair(params, a, va, Vec3(0, 0, 54), vb);
  EXPECT_EQ(pass.flags, ef::kConflict | ef::kLoss);
  EXPECT_NEAR(pass.severity, 1.0 - 4.0 / 5.0, 1e-12);  // min(1 - 0/10, 1 - 4/5)
  EXPECT_LE(pass.t_in_s, 0.0);
  EXPECT_GE(pass.t_out_s, 0.0);
}

TEST(EvaluatePairTest, ZonesAndSeverityValues) {
  const ConflictParams params;
  const Vec3 zero = Vec3::Zero();
  const auto at = [&](const Vec3& b) { return EvaluatePair(params, zero, zero, b, zero); };
  EXPECT_EQ(at(Vec3(10.0, 0, 0)).flags, 0);  // on the rim: strict inequality
  EXPECT_EQ(at(Vec3(0, 0, 5.0)).flags, 0);
  const PairEncounter los = at(Vec3(6, 0, 1));
  EXPECT_EQ(los.flags, ef::kConflict | ef::kLoss);
  EXPECT_NEAR(los.severity, std::min(1 - 0.6, 1 - 0.2), 1e-12);
  // Hovering pairs: unbounded LoS interval, t_cpa = 0.
  EXPECT_EQ(los.t_in_s, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(los.t_out_s, std::numeric_limits<double>::infinity());
  EXPECT_EQ(los.t_cpa_s, 0.0);
  const PairEncounter nmac = at(Vec3(3, 0, 1.9));
  EXPECT_EQ(nmac.flags, ef::kConflict | ef::kLoss | ef::kNmac);
  EXPECT_NEAR(nmac.severity, std::min(1 - 0.3, 1 - 1.9 / 5), 1e-12);
  const PairEncounter hit = at(Vec3(1.0, 0.5, 0.5));
  EXPECT_EQ(hit.flags, ef::kConflict | ef::kLoss | ef::kNmac | ef::kCollision);
  EXPECT_NEAR(hit.distance_m, std::sqrt(1.5), 1e-12);
  EXPECT_NEAR(at(Vec3::Zero()).severity, 1.0, 1e-15);
  // Diverging pair outside the zone: no conflict although CPA (in the past) was close.
  EXPECT_EQ(EvaluatePair(params, zero, Vec3(-5, 0, 0), Vec3(20, 1, 0), Vec3(5, 0, 0)).flags, 0);
}

TEST(ConflictDetectorTest, GridEqualsBruteForceOnRandomConfigurations) {
  const ConflictParams params;
  ConflictDetector grid(params, DetectionMode::kGrid);
  ConflictDetector brute(params, DetectionMode::kBruteForce);
  std::size_t total = 0;
  for (const std::size_t n : {10u, 60u, 300u, 1000u, 2000u}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      for (const bool cluster : {false, true}) {
        const Fleet f = RandomFleet(n, seed * 101 + n, cluster);
        const auto g = grid.Detect(f.p, f.v, f.active);
        const auto b = brute.Detect(f.p, f.v, f.active);
        const std::vector<PairEncounter> ref = Reference(params, f);
        ASSERT_EQ(g.size(), b.size()) << "n=" << n << " seed=" << seed << " cluster=" << cluster;
        ASSERT_EQ(g.size(), ref.size());
        for (std::size_t k = 0; k < g.size(); ++k) {
          ExpectSameEncounter(g[k], b[k]);
          ExpectSameEncounter(g[k], ref[k]);
          if (k > 0) {
            EXPECT_TRUE(g[k - 1].i < g[k].i || (g[k - 1].i == g[k].i && g[k - 1].j < g[k].j));
          }
        }
        EXPECT_EQ(grid.stats().candidates, brute.stats().candidates);
        EXPECT_EQ(grid.stats().active, brute.stats().active);
        total += g.size();
      }
    }
  }
  EXPECT_GT(total, 1000u);  // the configurations do exercise encounters
}

TEST(ConflictDetectorTest, ThreadedGridGivesIdenticalOutput) {
  const ConflictParams params;
  for (const bool cluster : {false, true}) {
    const Fleet f = RandomFleet(3000, 77, cluster);
    ConflictDetector one(params);
    const auto detected = one.Detect(f.p, f.v, f.active);
    const std::vector<PairEncounter> expected(detected.begin(), detected.end());
    ASSERT_FALSE(expected.empty());
    for (const int threads : {2, 3, 8}) {
      ConflictDetector many(params);
      many.set_threads(threads);
      EXPECT_EQ(many.threads(), threads);
      for (int repeat = 0; repeat < 2; ++repeat) {  // the workers' buffers are reused
        const auto got = many.Detect(f.p, f.v, f.active);
        ASSERT_EQ(got.size(), expected.size()) << threads << " threads";
        for (std::size_t k = 0; k < got.size(); ++k) ExpectSameEncounter(got[k], expected[k]);
        EXPECT_EQ(many.stats().candidates, one.stats().candidates);
        EXPECT_EQ(many.stats().active, one.stats().active);
      }
    }
  }
  ConflictDetector d(params);
  EXPECT_THROW(d.set_threads(0), std::invalid_argument);
}

TEST(ConflictDetectorTest, GridEqualsBruteForceWithDronesOnCellBoundaries) {
  ConflictParams params;
  params.lookahead_s = 2.0;
  ConflictDetector grid(params, DetectionMode::kGrid);
  ConflictDetector brute(params, DetectionMode::kBruteForce);
  // Speeds fixed at 3 m/s so the reach (hence the cell edge) is the same at every step.
  std::mt19937_64 rng(77);
  std::uniform_int_distribution<int> k(-5, 5);
  std::uniform_int_distribution<int> dir(0, 5);
  Fleet f;
  f.p.assign(800, Vec3::Zero());
  f.v.resize(800);
  f.active.assign(800, 1);
  const Vec3 dirs[6] = {Vec3(3, 0, 0),  Vec3(-3, 0, 0), Vec3(0, 3, 0),
                        Vec3(0, -3, 0), Vec3(0, 0, 3),  Vec3(0, 0, -3)};
  for (Vec3& v : f.v) v = dirs[dir(rng)];
  grid.Detect(f.p, f.v, f.active);
  const double cell = grid.grid().cell_size();
  ASSERT_GT(cell, grid.stats().reach_m);
  // Lattice of the cell edge (and half edges): every drone sits on cell faces or corners.
  for (Vec3& p : f.p) p = Vec3(k(rng) * cell, k(rng) * 0.5 * cell, k(rng) * cell);
  const auto g = grid.Detect(f.p, f.v, f.active);
  const auto b = brute.Detect(f.p, f.v, f.active);
  const std::vector<PairEncounter> ref = Reference(params, f);
  ASSERT_EQ(grid.grid().cell_size(), cell);
  ASSERT_EQ(g.size(), b.size());
  ASSERT_EQ(g.size(), ref.size());
  ASSERT_GT(g.size(), 0u);
  for (std::size_t n = 0; n < g.size(); ++n) {
    ExpectSameEncounter(g[n], b[n]);
    ExpectSameEncounter(g[n], ref[n]);
  }
}

TEST(ConflictDetectorTest, GridAndBruteForceGiveTheSameMetricsOverARun) {
  const ConflictParams params;
  ConflictDetector grid(params, DetectionMode::kGrid);
  ConflictDetector brute(params, DetectionMode::kBruteForce);
  SeparationMetrics mg, mb;
  Fleet f = RandomFleet(400, 5, true);
  const double dt = 0.1;
  for (int step = 0; step < 60; ++step) {
    mg.Step(grid.Detect(f.p, f.v, f.active), dt);
    mb.Step(brute.Detect(f.p, f.v, f.active), dt);
    for (std::size_t i = 0; i < f.p.size(); ++i) {
      f.p[i] += f.v[i] * dt;
      if (step == 30 && i % 7 == 0) f.active[i] ^= 1;  // departures and landings
    }
  }
  const RunMetrics a = mg.Summary(), b = mb.Summary();
  ExpectSameMetrics(a, b);
  EXPECT_GT(a.conflicts, 0);
  EXPECT_GT(a.loss_events, 0);
  for (std::size_t i = 0; i < f.p.size(); ++i) {
    EXPECT_EQ(mg.flight(i).los_time_s, mb.flight(i).los_time_s);
    EXPECT_EQ(mg.flight(i).conflicts, mb.flight(i).conflicts);
  }
}

TEST(ConflictDetectorTest, InactiveAndNonFiniteDronesAreSkipped) {
  const ConflictParams params;
  std::vector<Vec3> p = {Vec3(0, 0, 10), Vec3(1, 0, 10), Vec3(2, 0, 10), Vec3(3, 0, 10)};
  std::vector<Vec3> v(4, Vec3::Zero());
  v[2] = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  const std::vector<std::uint8_t> active = {1, 1, 1, 0};
  for (const DetectionMode mode : {DetectionMode::kGrid, DetectionMode::kBruteForce}) {
    ConflictDetector d(params, mode);
    const auto e = d.Detect(p, v, active);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].i, 0);
    EXPECT_EQ(e[0].j, 1);
    EXPECT_TRUE(e[0].collision());
    EXPECT_EQ(d.stats().active, 2u);
  }
}

TEST(ConflictDetectorTest, ReachCoversTheLookAhead) {
  ConflictDetector d;  // R 10, H 5, look-ahead 10 s
  EXPECT_NEAR(d.ReachFor(0.0), std::hypot(10.0, 5.0), 1e-5);
  EXPECT_NEAR(d.ReachFor(7.5), std::hypot(10.0, 5.0) + 150.0, 1e-5);
  EXPECT_GE(d.ReachFor(7.5), std::hypot(10.0, 5.0) + 150.0);
  // A pair entering LoS just before the look-ahead ends is found although it starts far away.
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(159.0, 0, 0)};
  const std::vector<Vec3> v = {Vec3(7.5, 0, 0), Vec3(-7.5, 0, 0)};
  const auto e = d.Detect(p, v, {});
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(e[0].conflict());
  EXPECT_NEAR(e[0].t_in_s, 149.0 / 15.0, 1e-9);
}

TEST(ConflictDetectorTest, BuffersAreReusedAfterWarmUp) {
  ConflictDetector d;
  Fleet f = RandomFleet(500, 9, true);
  d.Detect(f.p, f.v, f.active);
  const PairEncounter* data = d.Detect(f.p, f.v, f.active).data();
  for (int step = 0; step < 5; ++step) {
    EXPECT_EQ(d.Detect(f.p, f.v, f.active).data(), data);
  }
}

}  // namespace
}  // namespace utm
