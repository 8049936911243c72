#include "policy/orca_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "policy/fleet_controller.h"
#include "tests/policy/closed_loop.h"
#include "tests/utm/fleet_worlds.h"

namespace utm::policy {
namespace {

using utm::testing::addCruiser;
using utm::testing::emptyFleet;

struct OrcaOutcome {
  double min_distance = 1e9;  // smallest 3-D distance of any two flying drones [m]
  double max_horizontal_speed = 0.0;
  RunMetrics metrics;
  std::vector<Vec3> final_pos;
};

// Flies `fleet` closed loop with `mode` (kOrca or kNone).
OrcaOutcome fly(const Fleet& fleet, AvoidanceMode mode) {
  OrcaOutcome out;
  out.metrics = utm::testing::flyClosedLoop(fleet, mode, [&](const Fleet& f, const SimState& s) {
    for (int i = 0; i < f.size(); ++i) {
      if (!s.flying(i)) continue;
      out.max_horizontal_speed =
          std::max(out.max_horizontal_speed, std::hypot(s.vel[i].x(), s.vel[i].y()));
      for (int j = i + 1; j < f.size(); ++j) {
        if (s.flying(j))
          out.min_distance = std::min(out.min_distance, (s.pos[i] - s.pos[j]).norm());
      }
    }
    out.final_pos = s.pos;
  });
  return out;
}

TEST(OrcaControllerTest, ParametersComeFromTheDetectorAndTheEnvelope) {
  const Fleet f = emptyFleet();
  const OrcaParameters p = orcaParameters(f.world, f.conflict);
  EXPECT_DOUBLE_EQ(p.time_horizon_s, f.conflict.lookahead_s);
  EXPECT_DOUBLE_EQ(p.zone_radius_m, 1.1 * f.conflict.protected_radius_m);
  EXPECT_DOUBLE_EQ(p.zone_half_height_m, 1.1 * f.conflict.protected_half_height_m);
  EXPECT_DOUBLE_EQ(p.max_speed_mps, f.world.sim.velocity.max_speed);
  EXPECT_DOUBLE_EQ(p.sensing_range_m,
                   ConflictDetector(f.conflict).ReachFor(f.world.sim.velocity.max_speed));
  EXPECT_EQ(p.max_neighbors, 10);
  OrcaOptions bad;
  bad.max_neighbors = 0;
  EXPECT_THROW(orcaParameters(f.world, f.conflict, bad), std::invalid_argument);
}

TEST(OrcaControllerTest, HeadOnPairIn3dResolvesWithoutCollision) {
  // Two drones on one climbing / descending diagonal, flying at each other.
  Fleet f = emptyFleet();
  addCruiser(f, "up", FlightKind::kCooperative, Vec3(-50, -30, 15), Vec3(50, 30, 35));
  addCruiser(f, "down", FlightKind::kCooperative, Vec3(50, 30, 35), Vec3(-50, -30, 15));
  // (Flown straight at the same speed, they would meet at the origin at the same time.)
  const OrcaOutcome orca = fly(f, AvoidanceMode::kOrca);
  EXPECT_EQ(orca.metrics.collisions, 0);
  EXPECT_EQ(orca.metrics.nmac_events, 0);
  EXPECT_GT(orca.min_distance, ConflictParams{}.nmac_radius_m);
  EXPECT_EQ(orca.metrics.goals_reached, 2);
  EXPECT_LE(orca.max_horizontal_speed, f.world.sim.velocity.max_speed + 1e-9);
}

TEST(OrcaControllerTest, NonCooperativeIntruderIsAvoidedWithFullResponsibility) {
  Fleet f = emptyFleet();
  addCruiser(f, "own", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "intruder", FlightKind::kNonCooperative, Vec3(60, 0, 20), Vec3(-100, 0, 20));
  EXPECT_EQ(fly(f, AvoidanceMode::kNone).metrics.collisions, 1);
  const OrcaOutcome orca = fly(f, AvoidanceMode::kOrca);
  EXPECT_EQ(orca.metrics.collisions, 0);
  EXPECT_EQ(orca.metrics.nmac_events, 0);
  EXPECT_EQ(orca.metrics.goals_reached, 2);
}

// A Hero + Friend formation (3 m apart, inside each other's zone) meets a non-cooperative drone
// head-on: the partners avoid it and keep clear of each other (the partner half-space).
TEST(OrcaControllerTest, FormationPartnersKeepClearOfEachOther) {
  const Fleet f = utm::testing::formationMeetsIntruder();
  EXPECT_GE(fly(f, AvoidanceMode::kNone).metrics.collisions, 1);
  const OrcaOutcome orca = fly(f, AvoidanceMode::kOrca);
  EXPECT_EQ(orca.metrics.collisions, 0);
  EXPECT_GT(orca.min_distance, ConflictParams{}.collision_radius_m);
  EXPECT_EQ(orca.metrics.goals_reached, 3);
}

// The classic ORCA test: N drones on a circle swap to the antipodes, all through the centre.
// `perturbed`: a small deterministic asymmetry of the start points (bearings + 0..0.49 rad,
// altitudes + 0..1.5 m), as RVO2's examples perturb their agents; without it the ring is exactly
// symmetric.
Fleet ring(int n, double radius, bool perturbed) {
  Fleet f = emptyFleet(Aabb{Vec3(-200, -200, 0), Vec3(200, 200, 60)}, 1200);
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n + (perturbed ? 0.07 * ((k * 5) % 8) : 0.0);
    const Vec3 p(radius * std::cos(a), radius * std::sin(a),
                 30.0 + (perturbed ? 0.5 * ((k * 3) % 4) : 0.0));
    addCruiser(f, "r" + std::to_string(k), FlightKind::kCooperative, p,
               Vec3(-p.x(), -p.y(), p.z()));
  }
  return f;
}

TEST(OrcaControllerTest, RingOfDronesSwappingPlacesKeepsSeparation) {
  const Fleet f = ring(8, 60.0, true);
  const OrcaOutcome none = fly(f, AvoidanceMode::kNone);
  EXPECT_GT(none.metrics.nmac_events, 0);
  const OrcaOutcome orca = fly(f, AvoidanceMode::kOrca);
  EXPECT_EQ(orca.metrics.collisions, 0);
  EXPECT_EQ(orca.metrics.nmac_events, 0);
  EXPECT_GT(orca.min_distance, ConflictParams{}.nmac_radius_m);
  EXPECT_EQ(orca.metrics.goals_reached, 8);
}

// The exactly symmetric ring jams at the centre (every drone's neighbours forbid the tangential
// motion that would let the ring turn; ORCA's known deadlock): it keeps separation all the same.
TEST(OrcaControllerTest, SymmetricRingJamsButKeepsSeparation) {
  const OrcaOutcome orca = fly(ring(8, 60.0, false), AvoidanceMode::kOrca);
  EXPECT_EQ(orca.metrics.collisions, 0);
  EXPECT_EQ(orca.metrics.nmac_events, 0);
  EXPECT_GT(orca.min_distance, ConflictParams{}.nmac_radius_m);
}

TEST(OrcaControllerTest, UsesAtMostMaxNeighborsNearestFirst) {
  // A 4 x 4 block of hovering-height drones 6 m apart.
  Fleet fleet = emptyFleet();
  for (int k = 0; k < 16; ++k) {
    const Vec3 p(6.0 * (k % 4), 6.0 * (k / 4), 20.0 + 0.5 * (k % 3));
    addCruiser(fleet, "b" + std::to_string(k), FlightKind::kCooperative, p, p + Vec3(100, 0, 0));
  }
  const Fleet f = configureFleet(fleet, AvoidanceMode::kOrca);
  FleetSim sim(f, 1);
  sim.sense();
  OrcaOptions o;
  o.max_neighbors = 3;
  OrcaController orca(f.world, f.conflict, o);
  std::vector<Vec3> velocities(f.size(), Vec3::Zero());
  const std::vector<std::uint8_t> apply(f.size(), 1);
  orca.decide(f.world, sim.state(), apply, f.partner, velocities);
  const SimState& s = sim.state();
  for (int i = 0; i < f.size(); ++i) {
    const auto used = orca.lastNeighbours(i);
    ASSERT_EQ(used.size(), 3u) << i;
    // The three nearest by (distance, index).
    std::vector<std::pair<double, int>> all;
    for (int j = 0; j < f.size(); ++j) {
      if (j != i) all.emplace_back((s.pos[j] - s.pos[i]).squaredNorm(), j);
    }
    std::sort(all.begin(), all.end());
    for (int k = 0; k < 3; ++k) EXPECT_EQ(used[k], all[k].second) << i << " " << k;
  }
}

TEST(OrcaControllerTest, SameInputSameRun) {
  const Fleet f = ring(6, 40.0, true);
  const OrcaOutcome a = fly(f, AvoidanceMode::kOrca);
  const OrcaOutcome b = fly(f, AvoidanceMode::kOrca);
  EXPECT_EQ(a.final_pos, b.final_pos);
  EXPECT_EQ(a.min_distance, b.min_distance);
  EXPECT_EQ(a.metrics.los_pair_time_s, b.metrics.los_pair_time_s);
  EXPECT_EQ(a.metrics.goals_reached, b.metrics.goals_reached);
  EXPECT_EQ(a.metrics.mean_path_efficiency, b.metrics.mean_path_efficiency);
}

}  // namespace
}  // namespace utm::policy
