#include "scenarios/corridor_builder.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "scenarios/corridor_loader.h"

namespace utm::scenario {
namespace {

const char* kCorridor = R"(name: "t"
volume { min { x: 0 y: 0 z: 0 } max { x: 400 y: 120 z: 60 } }
altitude_min_m: 20
altitude_max_m: 40
altitude_layers: 3
obstacle { id: "b" box { min { x: 180 y: 40 z: 0 } max { x: 220 y: 80 z: 70 } } }
vertiport { id: "A" position { x: 30 y: 60 z: 0 } pad_radius_m: 10 }
vertiport { id: "B" position { x: 370 y: 30 z: 0 } pad_radius_m: 10 }
vertiport { id: "C" position { x: 370 y: 90 z: 0 } pad_radius_m: 10 }
demand { concurrent { flights: 40 departure_window_s: 15 } }
mix { cooperative: 1 noncooperative: 1 interceptor_rate: 0.5 }
planning { octree_resolution_m: 1 }
)";

TEST(CorridorBuilderTest, SameSeedSameFleetOtherSeedOtherFleet) {
  const CorridorScenario c = parseCorridor(kCorridor, "t.pbtxt");
  const Fleet a = buildCorridorFleet(c, 7), b = buildCorridorFleet(c, 7),
              d = buildCorridorFleet(c, 8);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.world.agents[i].id, b.world.agents[i].id);
    EXPECT_EQ(a.world.agents[i].start, b.world.agents[i].start);
    EXPECT_EQ(a.world.agents[i].route, b.world.agents[i].route);
    EXPECT_EQ(a.depart_step[i], b.depart_step[i]);
    EXPECT_EQ(a.kind[i], b.kind[i]);
    EXPECT_EQ(a.partner[i], b.partner[i]);
    EXPECT_EQ(a.target(i), b.target(i));
  }
  EXPECT_EQ(a.max_steps, b.max_steps);
  bool differs = a.size() != d.size();
  for (int i = 0; !differs && i < a.size(); ++i) {
    differs = a.world.agents[i].start != d.world.agents[i].start;
  }
  EXPECT_TRUE(differs);
}

TEST(CorridorBuilderTest, FlightsRespectTheCorridorAndTheMix) {
  const CorridorScenario c = parseCorridor(kCorridor, "t.pbtxt");
  const Fleet f = buildCorridorFleet(c, 3);
  int flights = 0, coop = 0, noncoop = 0, partners = 0, interceptors = 0;
  std::set<double> cruise;
  for (int i = 0; i < f.size(); ++i) {
    const AgentSpec& a = f.world.agents[i];
    EXPECT_TRUE(f.world.airspace.contains(a.start)) << a.id;
    for (const utm::Vec3& p : a.route) EXPECT_TRUE(f.world.airspace.contains(p)) << a.id;
    EXPECT_GE(f.depart_step[i], 0);
    if (f.kind[i] == FlightKind::kInterceptor) {
      ++interceptors;
      ASSERT_GE(f.target(i), 0);
      EXPECT_NE(f.kind[f.target(i)], FlightKind::kInterceptor);
      EXPECT_EQ(f.world.agents[i].role, utm::Role::kAdversary);
      // Spawned 10..20 m (+ altitude jitter) from its encounter point.
      const double d = (a.start - a.route.front()).norm();
      EXPECT_GE(d, 9.9);
      EXPECT_LE(d, 20.1);
      continue;
    }
    EXPECT_GT(a.nominal_length, 2.0 * 20.0 + 50.0) << a.id;  // climb + cruise + landing
    if (f.partner[i] >= 0 && f.partner[f.partner[i]] == i && f.partner[i] < i) {
      ++partners;
      EXPECT_NEAR((a.start - f.world.agents[f.partner[i]].start).norm(), 3.0, 1e-9);
      EXPECT_EQ(f.depart_step[i], f.depart_step[f.partner[i]]);
      continue;
    }
    ++flights;
    (f.kind[i] == FlightKind::kCooperative ? coop : noncoop)++;
    EXPECT_LE(f.depart_step[i], 150);  // 15 s window at dt = 0.1 s
    cruise.insert(a.route.front().z());
    // Pads: start within 10 m of a vertiport, on the ground.
    EXPECT_DOUBLE_EQ(a.start.z(), 0.0);
  }
  EXPECT_EQ(flights, 40);
  EXPECT_EQ(partners, coop);
  EXPECT_GT(coop, 10);
  EXPECT_GT(noncoop, 10);
  EXPECT_GT(interceptors, 8);
  EXPECT_LT(interceptors, 32);
  EXPECT_EQ(cruise, (std::set<double>{20.0, 30.0, 40.0}));
  // No route segment enters the building.
  for (const AgentSpec& a : f.world.agents) {
    for (const utm::Vec3& p : a.route) EXPECT_FALSE(f.world.obstacles[0].contains(p)) << a.id;
  }
}

TEST(CorridorBuilderTest, DensityOverrideAndFlowDemand) {
  const CorridorScenario c = parseCorridor(kCorridor, "t.pbtxt");
  CorridorOptions o;
  o.flights = 5;
  const Fleet f = buildCorridorFleet(c, 3, o);
  int flights = 0;
  for (int i = 0; i < f.size(); ++i) {
    flights += f.kind[i] != FlightKind::kInterceptor && (f.partner[i] < 0 || f.partner[i] > i);
  }
  EXPECT_EQ(flights, 5);
  std::string flow = kCorridor;
  flow.replace(flow.find("concurrent { flights: 40 departure_window_s: 15 }"), 49,
               "flow { flights_per_hour: 3600 duration_s: 60 }");
  const Fleet g = buildCorridorFleet(parseCorridor(flow, "f.pbtxt"), 3);
  int last = 0, n = 0;
  for (int i = 0; i < g.size(); ++i) {
    if (g.kind[i] == FlightKind::kInterceptor) continue;
    last = std::max(last, g.depart_step[i]);
    ++n;
  }
  EXPECT_LE(last, 600);
  EXPECT_GT(n, 30);  // ~60 flights (+ partners) expected
}

}  // namespace
}  // namespace utm::scenario
