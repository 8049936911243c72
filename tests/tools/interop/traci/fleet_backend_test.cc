// FleetBackend: a corridor fleet behind the TraCI Backend interface.
#include "tools/interop/traci/fleet_backend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"

namespace utm::traci {
namespace {

/// corridor_low (about 50 drones, staggered departures, interceptors), built once.
const Fleet& LowCorridor() {
  static const Fleet fleet = [] {
    const std::string path =
        std::string(UTM_SOURCE_DIR) + "/scenarios/corridors/corridor_low.pbtxt";
    const scenario::CorridorScenario c = scenario::loadCorridor(path);
    return scenario::buildCorridorFleet(c, c.seed(), {}, path);
  }();
  return fleet;
}

FleetBackendOptions NoAvoidance() {
  FleetBackendOptions o;
  o.mode = policy::AvoidanceMode::kNone;
  o.interceptors = policy::InterceptorMode::kPursuit;
  o.seed = 7;
  return o;
}

std::set<std::string> Flying(const FleetBackend& b) {
  std::set<std::string> ids;
  for (int i = 0; i < b.fleet().size(); ++i) {
    if (b.sim().state().flying(i)) ids.insert(b.fleet().world.agents[i].id);
  }
  return ids;
}

TEST(FleetBackend, DepartedAndArrivedFollowTheFleetStatuses) {
  FleetBackend b(LowCorridor(), NoAvoidance());
  std::set<std::string> present, seen, arrived;
  int loaded = 0;
  for (int k = 0; k < 400; ++k) {
    b.Step();
    loaded += static_cast<int>(b.LoadedIds().size());
    for (const std::string& id : b.DepartedIds()) {
      EXPECT_TRUE(present.insert(id).second) << id << " departed twice";
      EXPECT_TRUE(seen.insert(id).second) << id << " departed again after arriving";
    }
    for (const std::string& id : b.ArrivedIds()) {
      EXPECT_EQ(present.erase(id), 1u) << id << " arrived without departing";
      arrived.insert(id);
      const int i = b.IndexOf(id);
      EXPECT_NE(b.sim().state().status[i], AgentStatus::kFlying) << id;
    }
    const std::vector<std::string> ids = b.VehicleIds();
    ASSERT_EQ(std::set<std::string>(ids.begin(), ids.end()), present) << "step " << k;
    ASSERT_EQ(present, Flying(b)) << "step " << k;
    int scheduled = 0;
    for (const AgentStatus s : b.sim().state().status) scheduled += s == AgentStatus::kScheduled;
    EXPECT_EQ(b.MinExpectedNumber(), static_cast<int>(present.size()) + scheduled);
  }
  EXPECT_EQ(loaded, b.fleet().size());
  EXPECT_GE(seen.size(), 20u);
  EXPECT_GT(present.size(), 0u);
  EXPECT_NEAR(b.Time(), 400 * b.DeltaT(), 1e-9);
}

TEST(FleetBackend, VehiclesWithinEqualsBruteForceDistances) {
  FleetBackend b(LowCorridor(), NoAvoidance());
  for (int k = 0; k < 250; ++k) b.Step();
  const std::vector<std::string> ids = b.VehicleIds();
  ASSERT_GE(ids.size(), 20u);
  int nontrivial = 0;
  for (const double radius : {0.0, 50.0, 300.0, 2000.0}) {
    for (const std::string& ego : ids) {
      const Vec3 p = b.Vehicle(ego)->position;
      std::vector<std::string> expected;
      for (const std::string& other : ids) {
        if ((b.Vehicle(other)->position - p).norm() <= radius) expected.push_back(other);
      }
      const std::vector<std::string> got = b.VehiclesWithin(ego, radius);
      EXPECT_EQ(got, expected) << ego << " r = " << radius;
      // The server's default (every vehicle compared) gives the same answer.
      EXPECT_EQ(b.Backend::VehiclesWithin(ego, radius), expected) << ego << " r = " << radius;
      nontrivial += expected.size() > 1 && expected.size() < ids.size();
    }
  }
  EXPECT_GT(nontrivial, 0);
  EXPECT_TRUE(b.VehiclesWithin("no such drone", 50.0).empty());
}

/// A flying drone and, for contrast, its position one step later under its controller.
struct Probe {
  std::string id;
  Vec3 before;
};

Probe FirstFlying(FleetBackend& b) {
  while (b.VehicleIds().empty()) b.Step();
  const std::string id = b.VehicleIds().front();
  return {id, b.Vehicle(id)->position};
}

TEST(FleetBackend, ExternalControlHoldsThePoseMoveToXYPlacesIt) {
  FleetBackend b(LowCorridor(), NoAvoidance());
  for (int k = 0; k < 30; ++k) b.Step();
  const Probe d = FirstFlying(b);
  std::string error;
  ASSERT_TRUE(b.SetExternalControl(d.id, true, &error)) << error;
  EXPECT_TRUE(b.IsExternallyControlled(d.id));
  for (int k = 0; k < 5; ++k) b.Step();
  EXPECT_EQ(b.Vehicle(d.id)->position, d.before);
  EXPECT_DOUBLE_EQ(b.Vehicle(d.id)->speed, 0.0);
  const Vec3 target = d.before + Vec3(2.0, -1.0, 1.5);
  ASSERT_TRUE(b.MoveToXY(d.id, target.x(), target.y(), target.z(), 90.0, &error)) << error;
  b.Step();
  EXPECT_EQ(b.Vehicle(d.id)->position, target);
  EXPECT_NEAR(b.Vehicle(d.id)->speed, (target - d.before).norm() / b.DeltaT(), 1e-9);
  EXPECT_NEAR(b.Vehicle(d.id)->angle, 90.0, 1e-9);
  b.Step();
  EXPECT_EQ(b.Vehicle(d.id)->position, target);
  // Rejected poses: outside the airspace, inside tower_a, unknown vehicle.
  EXPECT_FALSE(b.MoveToXY(d.id, -100.0, 0.0, 10.0, std::nullopt, &error));
  EXPECT_NE(error.find("outside the airspace"), std::string::npos) << error;
  EXPECT_FALSE(b.MoveToXY(d.id, 320.0, 120.0, 30.0, std::nullopt, &error));
  EXPECT_NE(error.find("inside an obstacle"), std::string::npos) << error;
  EXPECT_FALSE(b.SetExternalControl("no such drone", true, &error));
  // Handed back: the controller moves it again (one 0.75 m move per step).
  ASSERT_TRUE(b.SetExternalControl(d.id, false, &error)) << error;
  EXPECT_FALSE(b.IsExternallyControlled(d.id));
  b.Step();
  EXPECT_NEAR((b.Vehicle(d.id)->position - target).norm(), b.fleet().world.sim.move_delta, 1e-6);
}

TEST(FleetBackend, SetSpeedFliesAlongTheHeadingUntilMinusOne) {
  FleetBackend b(LowCorridor(), NoAvoidance());
  for (int k = 0; k < 30; ++k) b.Step();
  const Probe d = FirstFlying(b);
  std::string error;
  const double angle = b.Vehicle(d.id)->angle;
  ASSERT_TRUE(b.SetSpeed(d.id, 2.0, &error)) << error;
  EXPECT_TRUE(b.IsExternallyControlled(d.id));
  for (int k = 0; k < 10; ++k) b.Step();
  const VehicleState v = *b.Vehicle(d.id);
  EXPECT_NEAR((v.position - d.before).norm(), 10 * 2.0 * b.DeltaT(), 1e-9);
  EXPECT_NEAR(v.position.z(), d.before.z(), 1e-12);  // along the horizontal heading
  EXPECT_NEAR(v.speed, 2.0, 1e-9);
  EXPECT_NEAR(v.angle, angle, 1e-9);
  ASSERT_TRUE(b.SetSpeed(d.id, 0.0, &error)) << error;
  b.Step();
  EXPECT_EQ(b.Vehicle(d.id)->position, v.position);
  ASSERT_TRUE(b.SetSpeed(d.id, -1.0, &error)) << error;
  EXPECT_FALSE(b.IsExternallyControlled(d.id));
  b.Step();
  EXPECT_NEAR((b.Vehicle(d.id)->position - v.position).norm(), b.fleet().world.sim.move_delta,
              1e-6);
  EXPECT_FALSE(b.SetSpeed("no such drone", 1.0, &error));
}

TEST(FleetBackend, WithoutClientsTheRunIsTheFleetRun) {
  // The backend steps exactly as policy::runFleet: same flying set after every step.
  FleetBackend b(LowCorridor(), NoAvoidance());
  FleetSim sim(LowCorridor(), NoAvoidance().seed);
  policy::FleetController c(LowCorridor(), policy::AvoidanceMode::kNone);
  std::vector<int> actions(LowCorridor().size());
  for (int k = 0; k < 200; ++k) {
    b.Step();
    sim.sense();
    c.decide(sim, actions);
    sim.advance(actions);
    ASSERT_EQ(b.sim().state().pos, sim.state().pos) << "step " << k;
  }
}

}  // namespace
}  // namespace utm::traci
