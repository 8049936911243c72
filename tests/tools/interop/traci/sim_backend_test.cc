// SimBackend: the UTM simulator behind the TraCI Backend interface.
#include "tools/interop/traci/sim_backend.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "utm/actions.h"
#include "utm/fcd_writer.h"
#include "utm/step.h"

namespace utm::traci {
namespace {

/// Flies toward its reference direction, and draws from the controller stream so that the
/// stream's use is visible in the trajectory (climb or level at random).
class RandomForward final : public policy::Controller {
 public:
  int act(const World&, const SimState&, int, Rng& rng) override {
    return rng.uniform(0.0, 1.0) < 0.3 ? static_cast<int>(Action::kForwardClimb)
                                       : static_cast<int>(Action::kForwardLevel);
  }
};

World TwoDrones(int max_steps = 50) {
  World w;
  w.name = "two";
  w.airspace.lo = Vec3(-50, -50, 0);
  w.airspace.hi = Vec3(50, 50, 30);
  w.clearance = std::make_shared<ClearanceMap>(w.airspace, std::vector<Obstacle>{}, 1.0);
  w.sim.max_steps = max_steps;
  w.sensors.gps_sigma = 0.05;
  AgentSpec hero;
  hero.id = "h";
  hero.role = Role::kHero;
  hero.start = Vec3(0, 0, 5);
  hero.goal = Vec3(40, 0, 5);
  hero.route = {hero.goal};
  AgentSpec fr;
  fr.id = "f";
  fr.role = Role::kFriend;
  fr.start = Vec3(0, 10, 5);
  fr.goal = Vec3(-40, 10, 5);
  fr.route = {fr.goal};
  w.agents = {hero, fr};
  w.hero = 0;
  w.friend_ = 1;
  return w;
}

std::vector<std::unique_ptr<policy::Controller>> Controllers(int n) {
  std::vector<std::unique_ptr<policy::Controller>> c;
  for (int i = 0; i < n; ++i) c.push_back(std::make_unique<RandomForward>());
  return c;
}

TEST(SimBackend, ReproducesTheEpisodeRunnerLoop) {
  const World w = TwoDrones();
  SimBackend b(w, Controllers(2), 42);
  // The loop of policy::runEpisode for episode 0 of seed 42.
  const std::uint64_t es = deriveSeed(42, 0);
  SimState s = resetState(w, es);
  Rng crng(deriveSeed(es, 0xC0));
  RandomForward c0, c1;
  policy::Controller* cs[] = {&c0, &c1};
  std::vector<int> actions(2);
  ASSERT_EQ(b.VehicleIds(), (std::vector<std::string>{"h", "f"}));
  for (int k = 1; k <= 20; ++k) {
    for (int i = 0; i < 2; ++i) actions[i] = s.flying(i) ? cs[i]->act(w, s, i, crng) : 0;
    step(w, s, actions);
    b.Step();
    EXPECT_DOUBLE_EQ(b.Time(), k * 0.1);
    for (int i = 0; i < 2; ++i) {
      const auto v = b.Vehicle(w.agents[i].id);
      ASSERT_TRUE(v);
      EXPECT_EQ(v->position, s.pos[i]) << "step " << k;
      EXPECT_DOUBLE_EQ(v->speed, s.vel[i].norm());
      EXPECT_DOUBLE_EQ(v->angle, sumoAngle(s.heading[i]));
    }
  }
  EXPECT_EQ(b.Vehicle("h")->type_id, "hero");
  EXPECT_EQ(b.Vehicle("f")->type_id, "friend");
  EXPECT_EQ(b.Vehicle("f")->route_id, "f_route");
}

TEST(SimBackend, FirstStepReportsLoadedAndDeparted) {
  SimBackend b(TwoDrones(), Controllers(2), 1);
  EXPECT_TRUE(b.DepartedIds().empty());
  EXPECT_EQ(b.MinExpectedNumber(), 2);
  b.Step();
  EXPECT_EQ(b.LoadedIds(), (std::vector<std::string>{"h", "f"}));
  EXPECT_EQ(b.DepartedIds(), (std::vector<std::string>{"h", "f"}));
  b.Step();
  EXPECT_TRUE(b.DepartedIds().empty());
  EXPECT_TRUE(b.LoadedIds().empty());
}

TEST(SimBackend, EpisodeEndLeavesDronesArrived) {
  SimBackend b(TwoDrones(5), Controllers(2), 1);
  for (int k = 0; k < 4; ++k) b.Step();
  EXPECT_TRUE(b.ArrivedIds().empty());
  b.Step();  // step 5 = max_steps: timeout
  EXPECT_EQ(b.state().outcome, EpisodeStatus::kTimeout);
  EXPECT_EQ(b.ArrivedIds(), (std::vector<std::string>{"h", "f"}));
  EXPECT_TRUE(b.VehicleIds().empty());
  EXPECT_EQ(b.MinExpectedNumber(), 0);
  EXPECT_FALSE(b.Vehicle("h"));
  b.Step();
  EXPECT_DOUBLE_EQ(b.Time(), 0.6);
  EXPECT_TRUE(b.ArrivedIds().empty());
}

TEST(SimBackend, ExternalDroneHoldsAndFollowsMoveToXY) {
  SimBackend b(TwoDrones(), Controllers(2), 3);
  std::string err;
  ASSERT_TRUE(b.SetExternalControl("f", true, &err));
  EXPECT_TRUE(b.IsExternallyControlled("f"));
  const Vec3 p0 = b.Vehicle("f")->position;
  b.Step();
  b.Step();
  EXPECT_EQ(b.Vehicle("f")->position, p0);
  EXPECT_DOUBLE_EQ(b.Vehicle("f")->speed, 0.0);
  ASSERT_TRUE(b.MoveToXY("f", 1.0, 12.0, 7.0, 90.0, &err)) << err;
  b.Step();
  EXPECT_EQ(b.Vehicle("f")->position, Vec3(1, 12, 7));
  EXPECT_NEAR(b.Vehicle("f")->angle, 90.0, 1e-9);
  EXPECT_NEAR(b.Vehicle("f")->speed, (Vec3(1, 12, 7) - p0).norm() / 0.1, 1e-9);
  b.Step();
  EXPECT_DOUBLE_EQ(b.Vehicle("f")->speed, 0.0);
  // Back to its controller: it moves one action (0.75 m) per step.
  ASSERT_TRUE(b.SetExternalControl("f", false, &err));
  b.Step();
  EXPECT_NEAR((b.Vehicle("f")->position - Vec3(1, 12, 7)).norm(), 0.75, 1e-9);
}

TEST(SimBackend, HeroCollidesWithAnExternalDrone) {
  SimBackend b(TwoDrones(), Controllers(2), 3);
  std::string err;
  ASSERT_TRUE(b.SetExternalControl("f", true, &err));
  const Vec3 h = b.Vehicle("h")->position;
  // Park the external friend just ahead of the Hero.
  ASSERT_TRUE(b.MoveToXY("f", h.x() + 1.0, h.y(), h.z(), std::nullopt, &err)) << err;
  b.Step();
  EXPECT_EQ(b.state().outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(b.state().collision, CollisionKind::kFriend);
  EXPECT_EQ(b.ArrivedIds(), (std::vector<std::string>{"h", "f"}));
}

TEST(SimBackend, MoveToXYRejectsBadPoses) {
  World w = TwoDrones();
  Obstacle box;
  box.shape = Obstacle::Shape::kBox;
  box.box.lo = Vec3(20, -5, 0);
  box.box.hi = Vec3(25, 5, 20);
  w.obstacles.push_back(box);
  SimBackend b(w, Controllers(2), 3);
  std::string err;
  EXPECT_FALSE(b.MoveToXY("h", 500, 0, std::nullopt, std::nullopt, &err));
  EXPECT_NE(err.find("outside the airspace"), std::string::npos) << err;
  EXPECT_FALSE(b.MoveToXY("h", 22, 0, 5.0, std::nullopt, &err));
  EXPECT_NE(err.find("obstacle"), std::string::npos) << err;
  EXPECT_FALSE(b.MoveToXY("nobody", 0, 0, std::nullopt, std::nullopt, &err));
  EXPECT_EQ(err, "Vehicle 'nobody' is not known.");
  EXPECT_FALSE(b.SetExternalControl("nobody", true, &err));
  const Vec3 h = b.Vehicle("h")->position;
  ASSERT_TRUE(b.MoveToXY("h", 3, 4, std::nullopt, std::nullopt, &err));
  EXPECT_EQ(b.Vehicle("h")->position, Vec3(3, 4, h.z()));
}

TEST(SimBackend, ObserverSeesResetAndEverySimulatedStep) {
  SimBackend b(TwoDrones(3), Controllers(2), 3);
  std::vector<double> times;
  b.SetStepObserver([&](const World&, const SimState&, double t) { times.push_back(t); });
  for (int k = 0; k < 5; ++k) b.Step();
  ASSERT_EQ(times.size(), 4u);  // reset + 3 steps; none after the episode ended
  EXPECT_DOUBLE_EQ(times[3], 0.3);
}

TEST(SimBackend, RejectsMissingControllers) {
  EXPECT_THROW(SimBackend(TwoDrones(), Controllers(1), 1), std::invalid_argument);
}

}  // namespace
}  // namespace utm::traci
