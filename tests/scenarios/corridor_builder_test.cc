#include "scenarios/corridor_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/corridor_loader.h"
#include "scenarios/input_limits.h"
#include "scenarios/scenario_error.h"
#include "utm/route_planner.h"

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

// Expects two fleets built from the same file and seed to be identical.
void expectSameFleet(const Fleet& a, const Fleet& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.world.agents[i].id, b.world.agents[i].id);
    EXPECT_EQ(a.world.agents[i].start, b.world.agents[i].start);
    EXPECT_EQ(a.world.agents[i].route, b.world.agents[i].route);
    EXPECT_EQ(a.departStep(i), b.departStep(i));
    EXPECT_EQ(a.kind[i], b.kind[i]);
    EXPECT_EQ(a.partner[i], b.partner[i]);
    EXPECT_EQ(a.target(i), b.target(i));
  }
  EXPECT_EQ(a.max_steps, b.max_steps);
}

// True when the fleets differ in size or in some drone's start or route.
bool fleetsDiffer(const Fleet& a, const Fleet& d) {
  bool differs = a.size() != d.size();
  for (int i = 0; !differs && i < a.size(); ++i) {
    differs = a.world.agents[i].start != d.world.agents[i].start ||
              a.world.agents[i].route != d.world.agents[i].route;
  }
  return differs;
}

TEST(CorridorBuilderTest, SameSeedSameFleetOtherSeedOtherFleet) {
  const CorridorScenario c = parseCorridor(kCorridor, "t.pbtxt");
  expectSameFleet(buildCorridorFleet(c, 7), buildCorridorFleet(c, 7));
  EXPECT_TRUE(fleetsDiffer(buildCorridorFleet(c, 7), buildCorridorFleet(c, 8)));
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
    EXPECT_GE(f.departStep(i), 0);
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
      EXPECT_EQ(f.departStep(i), f.departStep(f.partner[i]));
      continue;
    }
    ++flights;
    (f.kind[i] == FlightKind::kCooperative ? coop : noncoop)++;
    EXPECT_LE(f.departStep(i), 150);  // 15 s window at dt = 0.1 s
    cruise.insert(a.route.front().z());
    // Pads: start within 10 m of a vertiport, on the ground.
    EXPECT_DOUBLE_EQ(a.start.z(), 0.0);
  }
  EXPECT_EQ(flights, 40);
  // A leader flies alone when neither shifted copy of its route clears the building.
  EXPECT_LE(partners, coop);
  EXPECT_GT(partners, coop / 2);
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

// Horizontal distance [m] from q to the polyline start, route[0..].
double horizontalDistanceToPath(const utm::Vec3& q, const utm::Vec3& start,
                                const std::vector<utm::Vec3>& route) {
  const auto flat = [](utm::Vec3 v) {
    v.z() = 0.0;
    return v;
  };
  double best = (flat(q) - flat(start)).norm();
  utm::Vec3 prev = start;
  for (const utm::Vec3& p : route) {
    const utm::Vec3 a = flat(prev), b = flat(p), d = b - a;
    const double t =
        d.squaredNorm() > 0 ? std::clamp((flat(q) - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (flat(q) - (a + t * d)).norm());
    prev = p;
  }
  return best;
}

// The Friend flies the leader's route shifted sideways by the formation offset (3 m), so the two
// paths never cross, also where OMPL bends the leader's route around a building.
TEST(CorridorBuilderTest, FriendsFlyAParallelCopyOfTheLeaderRoute) {
  const CorridorScenario c = parseCorridor(kCorridor, "t.pbtxt");
  int pairs = 0, bent = 0;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const Fleet f = buildCorridorFleet(c, seed);
    for (int i = 0; i < f.size(); ++i) {
      const int j = f.partner[i];
      if (j < 0 || j < i) continue;  // i leads, j is its Friend
      ++pairs;
      const AgentSpec& lead = f.world.agents[i];
      const AgentSpec& fr = f.world.agents[j];
      ASSERT_EQ(fr.route.size(), lead.route.size()) << fr.id;
      bent += lead.route.size() > 3;
      for (const utm::Vec3& p : fr.route) {
        const double d = horizontalDistanceToPath(p, lead.start, lead.route);
        EXPECT_GE(d, 3.0 - 1e-6) << fr.id;
        EXPECT_LE(d, 6.0 + 1e-6) << fr.id;
      }
      for (std::size_t k = 0; k < fr.route.size(); ++k) {
        EXPECT_DOUBLE_EQ(fr.route[k].z(), lead.route[k].z()) << fr.id;
      }
    }
  }
  EXPECT_GT(pairs, 20);
  EXPECT_GT(bent, 0);  // some routes bend around the building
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
    last = std::max(last, g.departStep(i));
    ++n;
  }
  EXPECT_LE(last, 600);
  EXPECT_GT(n, 30);  // ~60 flights (+ partners) expected
}

// Z-shaped tube, 60 m wide, a post inside it next to the centreline (not on it).
const char* kTube = R"(name: "z"
tube {
  centreline { x: 0 y: 0 }
  centreline { x: 200 y: 0 }
  centreline { x: 200 y: 150 }
  centreline { x: 400 y: 150 }
  width_m: 60
}
altitude_min_m: 20
altitude_max_m: 40
altitude_layers: 3
obstacle { id: "post" cylinder { base { x: 100 y: 18 z: 0 } radius: 4 height: 70 } }
vertiport { id: "A" position { x: 20 y: 5 z: 0 } pad_radius_m: 15 }
vertiport { id: "B" position { x: 195 y: 75 z: 0 } pad_radius_m: 15 }
vertiport { id: "C" position { x: 380 y: 140 z: 0 } pad_radius_m: 15 }
demand { concurrent { flights: 40 departure_window_s: 15 } }
mix { cooperative: 2 noncooperative: 1 interceptor_rate: 0.3 }
planning { octree_resolution_m: 1 }
)";

TEST(CorridorBuilderTest, BudgetBoundsTheFlightsAndTheTubeRouteTests) {
  const CorridorScenario box = parseCorridor(kCorridor, "t.pbtxt");
  CorridorOptions o;
  o.flights = kMaxFlights;
  EXPECT_NO_THROW(checkFleetBudget(box, o));
  o.flights = kMaxFlights + 1;
  EXPECT_THROW(checkFleetBudget(box, o), std::invalid_argument);  // a sweep's --densities
  EXPECT_THROW(buildCorridorFleet(box, 1, o), std::invalid_argument);

  // Tube of 44 points: (44 + 3)^2 / 2 = 1104.5 route tests per flight.
  CorridorScenario tube = parseCorridor(kTube, "z.pbtxt");
  for (int k = 0; k < 40; ++k) {
    *tube.mutable_tube()->add_centreline() = tube.tube().centreline(k % 4);
  }
  o.flights = static_cast<int>(kMaxTubeRouteTests / 1104.5);
  EXPECT_NO_THROW(checkFleetBudget(tube, o));
  o.flights += 1;
  EXPECT_THROW(checkFleetBudget(tube, o), std::invalid_argument);
  // The file's own demand over the bound: a ScenarioError at the demand.
  tube.mutable_demand()->mutable_concurrent()->set_flights(o.flights);
  try {
    checkFleetBudget(tube, {}, "z.pbtxt");
    ADD_FAILURE() << "a 44-point tube with " << o.flights << " flights passed";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field_path(), "demand.concurrent.flights") << e.what();
  }
}

// Many buildings and many vertiport pairs on many layers: every flight's plan and route checks
// against 10,000 obstacles. The build stops at the planning work budget with an error at
// `planning`, after about kMaxRouteObstacleChecks checks, instead of running for many minutes.
TEST(CorridorBuilderTest, PlanningWorkBudgetStopsABuildOfManyRoutesAmongManyBuildings) {
  CorridorScenario c = parseCorridor(kCorridor, "t.pbtxt");
  c.clear_obstacle();
  c.clear_vertiport();
  c.mutable_volume()->mutable_max()->set_x(4000);
  c.mutable_volume()->mutable_max()->set_y(4000);
  c.set_altitude_layers(50);
  c.mutable_planning()->set_octree_resolution_m(10);
  for (int i = 0; i < kMaxObstacles; ++i) {  // a 100 x 100 grid of 2 m huts, 10 m high
    Obstacle* o = c.add_obstacle();
    o->set_id("hut" + std::to_string(i));
    const double x = 20.0 + 40.0 * (i % 100), y = 20.0 + 40.0 * (i / 100);
    Vec3* lo = o->mutable_box()->mutable_min();
    lo->set_x(x);
    lo->set_y(y);
    Vec3* hi = o->mutable_box()->mutable_max();
    hi->set_x(x + 2);
    hi->set_y(y + 2);
    hi->set_z(10);
  }
  for (int v = 0; v < 60; ++v) {  // pads between the huts
    Vertiport* p = c.add_vertiport();
    p->set_id("v" + std::to_string(v));
    p->mutable_position()->set_x(40.0 + 40.0 * (7 * v % 97));
    p->mutable_position()->set_y(40.0 + 40.0 * (13 * v % 97));
    p->set_pad_radius_m(1);
  }
  CorridorOptions o;
  o.flights = 20000;
  try {
    buildCorridorFleet(c, 1, o, "many.pbtxt");
    ADD_FAILURE() << "built";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field_path(), "planning") << e.what();
    EXPECT_NE(std::string(e.what()).find("obstacle checks"), std::string::npos) << e.what();
  }
  // The same corridor with fewer flights builds.
  o.flights = 50;
  EXPECT_GE(buildCorridorFleet(c, 1, o, "many.pbtxt").size(), 50);
}

// Largest horizontal distance from the centreline over the drone's whole polyline (sampled
// every 0.1 m), in metres.
double worstDistance(const PolylineTube& tube, const AgentSpec& a) {
  double worst = tube.distance(a.start);
  utm::Vec3 prev = a.start;
  for (const utm::Vec3& p : a.route) {
    const int n = std::max(1, static_cast<int>((p - prev).norm() / 0.1));
    for (int k = 0; k <= n; ++k) worst = std::max(worst, tube.distance(prev + (p - prev) * k / n));
    prev = p;
  }
  return worst;
}

TEST(CorridorBuilderTest, TubeRoutesStayInsideTheTubeForEverySeed) {
  const CorridorScenario c = parseCorridor(kTube, "z.pbtxt");
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const Fleet f = buildCorridorFleet(c, seed);
    ASSERT_TRUE(f.tube.has_value());
    const PolylineTube& tube = *f.tube;
    EXPECT_DOUBLE_EQ(tube.halfWidth(), 30.0);
    EXPECT_DOUBLE_EQ(tube.ceiling(), 50.0);
    // World airspace = the tube's bounding box.
    EXPECT_TRUE(f.world.airspace.lo.isApprox(utm::Vec3(-30, -30, 0)));
    EXPECT_TRUE(f.world.airspace.hi.isApprox(utm::Vec3(430, 180, 50)));
    int flights = 0;
    for (int i = 0; i < f.size(); ++i) {
      const AgentSpec& a = f.world.agents[i];
      if (f.kind[i] == FlightKind::kInterceptor) {
        EXPECT_TRUE(tube.contains(a.start)) << seed << " " << a.id;  // spawn clamped in
        continue;
      }
      ++flights;
      EXPECT_LE(worstDistance(tube, a), 30.0 + 1e-9) << seed << " " << a.id;
      for (const utm::Vec3& p : a.route) EXPECT_TRUE(tube.contains(p)) << seed << " " << a.id;
      // Clear of the post by half the planning margin (1 m default; the builder verifies it).
      utm::Vec3 prev = a.start;
      for (const utm::Vec3& p : a.route) {
        EXPECT_GE(segmentObstacleDistance(prev, p, f.world.obstacles[0]), 0.5) << a.id;
        prev = p;
      }
    }
    EXPECT_GT(flights, 40);  // 40 flights + Friends
  }
}

TEST(CorridorBuilderTest, TubeFleetIsDeterministicPerSeed) {
  const CorridorScenario c = parseCorridor(kTube, "z.pbtxt");
  expectSameFleet(buildCorridorFleet(c, 9), buildCorridorFleet(c, 9));
  EXPECT_TRUE(fleetsDiffer(buildCorridorFleet(c, 9), buildCorridorFleet(c, 10)));
}

TEST(CorridorBuilderTest, TubeRoutesFollowTheBendsOfTheCentreline) {
  // One flight A -> C: its cruise must pass both bends' neighbourhoods instead of the straight
  // line from A to C (which leaves the tube).
  std::string t = kTube;
  t.replace(t.find("flights: 40"), 11, "flights: 60");
  const Fleet f = buildCorridorFleet(parseCorridor(t, "z.pbtxt"), 1);
  int long_haul = 0;
  for (int i = 0; i < f.size(); ++i) {
    const AgentSpec& a = f.world.agents[i];
    if (f.kind[i] == FlightKind::kInterceptor || a.id.find("-A-C") == std::string::npos) continue;
    ++long_haul;
    EXPECT_GE(a.route.size(), 5u) << a.id;  // top, >= 2 bend points, cruise end, goal
    EXPECT_FALSE(f.tube->containsSegment(a.route.front(), a.route[a.route.size() - 2]));
  }
  EXPECT_GT(long_haul, 0);
}

}  // namespace
}  // namespace utm::scenario
