#include "tools/experiments/fleet_bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace utm::experiments {
namespace {

TEST(FleetBenchTest, SyntheticFleetHasTheRequestedMixAndDensity) {
  const Fleet f = syntheticFleet(100, 1000.0, 0.05, 42);
  ASSERT_EQ(f.size(), 100);
  EXPECT_NO_THROW(f.validate());
  int interceptors = 0;
  for (int i = 0; i < f.size(); ++i) {
    if (f.kind[i] == FlightKind::kInterceptor) {
      ++interceptors;
      EXPECT_EQ(f.world.agents[i].role, Role::kAdversary);
      EXPECT_EQ(f.kind[f.target(i)], FlightKind::kCooperative);
    } else if (f.partner[i] >= 0) {
      EXPECT_EQ(f.partner[f.partner[i]], i);  // formation pairs are mutual
    }
  }
  EXPECT_EQ(interceptors, 5);
  // 100 drones at 1,000 per km^2 -> a square of 0.1 km^2.
  const Vec3 extent = f.world.airspace.hi - f.world.airspace.lo;
  EXPECT_NEAR(extent.x() * extent.y(), 1e5, 1.0);
  // Same seed, same fleet.
  const Fleet g = syntheticFleet(100, 1000.0, 0.05, 42);
  EXPECT_EQ(g.world.agents[7].start, f.world.agents[7].start);
  EXPECT_EQ(g.world.agents[7].goal, f.world.agents[7].goal);
}

TEST(FleetBenchTest, TimesEverySizeWithFreshNetsWhenCheckpointsAreMissing) {
  FleetBenchConfig c;
  c.sizes = {20, 40};
  c.steps = 1;
  c.policy = "/nonexistent/hero.ckpt";
  c.adversary_policy = "/nonexistent/adversary.ckpt";
  c.fleet_policy = "/nonexistent/fleet.ckpt";
  int calls = 0;
  const FleetBenchResult r = runFleetBench(c, [&](const FleetBenchResult& so_far) {
    ++calls;
    EXPECT_EQ(so_far.rows.size(), static_cast<std::size_t>(calls));
  });
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[1].drones, 40);
  EXPECT_EQ(r.rows[1].interceptors, 2);
  EXPECT_GT(r.rows[0].grid.step_ms, 0.0);
  EXPECT_GT(r.rows[0].brute.step_ms, 0.0);
  EXPECT_GT(r.rows[0].fleet.step_ms, 0.0);
  EXPECT_NE(r.policy_source.find("fresh"), std::string::npos);
  EXPECT_NE(r.fleet_source.find("fresh"), std::string::npos);
  EXPECT_FALSE(r.dense_kernel.empty());
  c.interceptor_share = 1.0;
  EXPECT_THROW(runFleetBench(c), std::invalid_argument);
}

}  // namespace
}  // namespace utm::experiments
