// DeliveryCosim over a scripted ground simulation: lockstep times, launch at the vehicle's
// position, delivery, return to a moving then parked vehicle, mirroring, lockstep errors.
#include "tools/interop/cosim/delivery_cosim.h"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/scripted_controllers.h"

namespace utm::cosim {
namespace {

/// Ground double: one vehicle driving east at `speed` until `park_time`, then parked.
class ScriptedGround final : public GroundSim {
 public:
  explicit ScriptedGround(double dt, double skew = 0.0) : dt_(dt), skew_(skew) {}
  double Time() override { return steps_ * dt_ + (steps_ > 3 ? skew_ : 0.0); }
  double DeltaT() override { return dt_; }
  void Step() override { ++steps_; }
  std::optional<Vec3> VehiclePosition(const std::string& id) override {
    if (id != "van") return std::nullopt;
    const double t = std::min(steps_ * dt_, park_time);
    return Vec3(10.0 + speed * t, 20.0, 0.0);
  }
  void ShowDrone(const std::string& id, const Vec3& p) override { shown[id] = p; }
  void HideDrone(const std::string& id) override {
    shown.erase(id);
    hidden.push_back(id);
  }
  double speed = 5.0;
  double park_time = 8.0;
  std::map<std::string, Vec3> shown;
  std::vector<std::string> hidden;

 private:
  double dt_;
  double skew_;
  long steps_ = 0;
};

World DeliveryWorld() {
  World w;
  w.name = "delivery";
  w.airspace.lo = Vec3(-50, -50, 0);
  w.airspace.hi = Vec3(150, 150, 30);
  w.clearance = std::make_shared<ClearanceMap>(w.airspace, std::vector<Obstacle>{}, 1.0);
  w.sim.max_steps = 100000;
  AgentSpec d;
  d.id = "d";
  d.role = Role::kFriend;
  d.start = Vec3(0, 0, 0);
  d.goal = Vec3(40, 60, 0);
  d.route = {Vec3(0, 0, 10.5), Vec3(40, 60, 10.5), d.goal};
  w.agents = {d};
  w.friend_ = 0;
  return w;
}

std::vector<std::unique_ptr<policy::Controller>> Follower() {
  std::vector<std::unique_ptr<policy::Controller>> c;
  c.push_back(std::make_unique<policy::RouteFollower>());
  return c;
}

TEST(DeliveryCosim, LaunchesAtTheVehiclePositionDeliversAndRecovers) {
  ScriptedGround ground(0.1);
  DeliveryCosim sim(DeliveryWorld(), Follower(), {{0, "van", 2.0, true, 1.0}}, ground, 1);
  sim.Start();
  EXPECT_EQ(sim.state().status[0], AgentStatus::kScheduled);
  EXPECT_TRUE(ground.shown.empty());
  for (int k = 0; k < 19; ++k) sim.Step();
  EXPECT_EQ(sim.phase(0), DeliveryPhase::kWaiting);
  sim.Step();  // t = 2.0
  ASSERT_EQ(sim.launches().size(), 1u);
  const LaunchRecord& l = sim.launches()[0];
  EXPECT_NEAR(l.time, 2.0, 1e-9);
  EXPECT_EQ(l.vehicle_pos, Vec3(20.0, 20.0, 0.0));
  EXPECT_EQ(l.drone_pos, l.vehicle_pos);
  EXPECT_EQ(sim.state().pos[0], l.vehicle_pos);
  EXPECT_EQ(ground.shown.at("d"), l.vehicle_pos);
  EXPECT_EQ(sim.phase(0), DeliveryPhase::kOutbound);
  int steps = 20;
  while (sim.phase(0) != DeliveryPhase::kRecovered && steps < 3000) {
    sim.Step();
    ++steps;
    if (sim.phase(0) == DeliveryPhase::kOnGround) {
      EXPECT_LE((sim.state().pos[0] - Vec3(40, 60, 0)).norm(), 1.0);
    }
    if (sim.phase(0) == DeliveryPhase::kOutbound || sim.phase(0) == DeliveryPhase::kReturning) {
      EXPECT_EQ(ground.shown.at("d"), sim.state().pos[0]);  // mirrored every step
    }
  }
  ASSERT_EQ(sim.phase(0), DeliveryPhase::kRecovered);
  ASSERT_EQ(sim.recoveries().size(), 1u);
  // Recovered at the parked van (x = 10 + 5 * 8 = 50).
  EXPECT_LE((sim.recoveries()[0].drone_pos - Vec3(50, 20, 0)).norm(), 1.0);
  EXPECT_EQ(ground.hidden, std::vector<std::string>{"d"});
  // Every step in lockstep.
  for (const LockstepRecord& r : sim.lockstep()) EXPECT_NEAR(r.utm_time, r.ground_time, 1e-9);
  EXPECT_EQ(static_cast<int>(sim.lockstep().size()), steps + 1);
}

TEST(DeliveryCosim, NoLaunchWhileTheVehicleIsAbsent) {
  ScriptedGround ground(0.1);
  DeliveryCosim sim(DeliveryWorld(), Follower(), {{0, "other", 0.0, true, 1.0}}, ground, 1);
  sim.Start();
  for (int k = 0; k < 10; ++k) sim.Step();
  EXPECT_EQ(sim.phase(0), DeliveryPhase::kWaiting);
  EXPECT_TRUE(sim.launches().empty());
}

TEST(DeliveryCosim, DetectsLostLockstep) {
  ScriptedGround ground(0.1, 0.05);
  DeliveryCosim sim(DeliveryWorld(), Follower(), {}, ground, 1);
  sim.Start();
  for (int k = 0; k < 3; ++k) sim.Step();
  EXPECT_THROW(sim.Step(), std::runtime_error);
}

TEST(DeliveryCosim, RequiresOneStepLength) {
  ScriptedGround ground(0.2);
  DeliveryCosim sim(DeliveryWorld(), Follower(), {}, ground, 1);
  EXPECT_THROW(sim.Start(), std::runtime_error);
}

TEST(DeliveryCosim, RejectsBadDeliveries) {
  ScriptedGround ground(0.1);
  EXPECT_THROW(DeliveryCosim(DeliveryWorld(), Follower(), {{1, "van", 0.0, true, 1.0}}, ground, 1),
               std::invalid_argument);
  EXPECT_THROW(DeliveryCosim(DeliveryWorld(), Follower(), {{0, "van", -1.0, true, 1.0}}, ground, 1),
               std::invalid_argument);
  EXPECT_THROW(DeliveryCosim(DeliveryWorld(), Follower(), {{0, "", 0.0, true, 1.0}}, ground, 1),
               std::invalid_argument);
  World w = DeliveryWorld();
  w.agents[0].role = Role::kHero;
  w.hero = 0;
  EXPECT_THROW(DeliveryCosim(w, Follower(), {{0, "van", 0.0, true, 1.0}}, ground, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::cosim
