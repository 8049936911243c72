#include "policy/collision_guard.h"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tests/utm/fleet_worlds.h"
#include "utm/actions.h"

namespace utm::policy {
namespace {

using utm::testing::addCruiser;
using utm::testing::emptyFleet;

// Drone 0 cruises east from the origin at 30 m; drone 1 sits at `other` (relative to it).
struct Scene {
  Fleet fleet;
  SimState state;
};

Scene scene(const Vec3& other, bool partners = true) {
  Scene p;
  p.fleet = emptyFleet();
  addCruiser(p.fleet, "a", FlightKind::kCooperative, Vec3(0, 0, 30), Vec3(150, 0, 30));
  addCruiser(p.fleet, "b", partners ? FlightKind::kCooperative : FlightKind::kNonCooperative,
             Vec3(0, 0, 30) + other, Vec3(150, 0, 30) + other);
  if (partners) p.fleet.partner = {1, 0};
  p.fleet.validate();
  p.state = resetState(p.fleet.world, 1);
  p.state.pos[0] = Vec3(0, 0, 30);
  p.state.pos[1] = Vec3(0, 0, 30) + other;
  return p;
}

std::array<float, kNumActions> preferring(Action a) {
  std::array<float, kNumActions> l{0.0f, 1.0f, 0.5f, 0.2f, 0.3f, -1.0f};
  l[static_cast<int>(a)] = 5.0f;
  return l;
}

int act(const Scene& p, const std::array<float, kNumActions>& logits) {
  CollisionGuard g(p.fleet.world, p.fleet.conflict);
  const std::vector<std::uint8_t> flying = {p.state.flying(0), p.state.flying(1)};
  g.index(p.state, flying);
  std::vector<std::int32_t> scratch;
  return g.act(p.fleet.world, p.state, 0, logits, scratch);
}

TEST(CollisionGuardTest, MaskedArgmaxPicksTheBestAllowedMove) {
  const std::array<float, kNumActions> l{0.0f, 3.0f, 1.0f, 1.0f, -1.0f, 2.0f};
  EXPECT_EQ(maskedArgmax(l, CollisionGuard::kAllMoves), 1);
  EXPECT_EQ(maskedArgmax(l, 0b101101), 5);  // 1 masked: 5 is next
  EXPECT_EQ(maskedArgmax(l, 0b001100), 2);  // a tie goes to the lower index
  EXPECT_EQ(maskedArgmax(l, 0), -1);
}

TEST(CollisionGuardTest, KeepOutIsTheScaledCollisionRadiusPlusOneMove) {
  Fleet f = emptyFleet();
  f.conflict.collision_radius_m = 1.5;
  f.world.sim.move_delta = 0.75;
  f.world.sim.velocity.max_speed = 5.0;  // 0.5 m per 0.1 s step: less than a move
  const CollisionGuard g(f.world, f.conflict);
  EXPECT_DOUBLE_EQ(g.keepOut(), 1.1 * 1.5 + 0.75);
  EXPECT_DOUBLE_EQ(g.reach(), g.keepOut() + 0.75 + 0.75);
  f.world.sim.velocity.max_speed = 20.0;  // 2 m per step
  EXPECT_DOUBLE_EQ(CollisionGuard(f.world, f.conflict).reach(), g.keepOut() + 0.75 + 2.0);
  EXPECT_DOUBLE_EQ(CollisionGuard(f.world, f.conflict, 1.0).keepOut(), 2.25);
  EXPECT_THROW(CollisionGuard(f.world, f.conflict, 0.9), std::invalid_argument);
}

TEST(CollisionGuardTest, MasksTheMoveIntoThePartnerAndFliesTheNextBestLogit) {
  const Scene p = scene(Vec3(0, 3, 0));  // 3 m to the left: a strafe left ends 2.25 m from it
  EXPECT_EQ(act(p, preferring(Action::kStrafeLeft)), static_cast<int>(Action::kForwardLevel));
  for (const Action a :
       {Action::kForwardLevel, Action::kStrafeRight, Action::kForwardClimb, Action::kBackward}) {
    EXPECT_EQ(act(p, preferring(a)), static_cast<int>(a)) << actionName(a);
  }
}

TEST(CollisionGuardTest, AllowedMovesAreTheSafeOnesAsBits) {
  const auto allowed = [](const Scene& p) {
    CollisionGuard g(p.fleet.world, p.fleet.conflict);
    const std::vector<std::uint8_t> flying = {p.state.flying(0), p.state.flying(1)};
    g.index(p.state, flying);
    std::vector<std::int32_t> scratch;
    return g.allowedMoves(p.fleet.world, p.state, 0, scratch);
  };
  EXPECT_EQ(allowed(scene(Vec3(0, 3, 0))),
            CollisionGuard::kAllMoves & ~(1u << static_cast<int>(Action::kStrafeLeft)));
  EXPECT_EQ(allowed(scene(Vec3(0, 20, 0))), CollisionGuard::kAllMoves);
  EXPECT_EQ(allowed(scene(Vec3(1.0, 0, 0))), 1u << static_cast<int>(Action::kBackward));
}

TEST(CollisionGuardTest, GuardsAgainstEveryDroneNotOnlyThePartner) {
  const Scene p = scene(Vec3(0, 3, 0), /*partners=*/false);
  EXPECT_EQ(act(p, preferring(Action::kStrafeLeft)), static_cast<int>(Action::kForwardLevel));
}

TEST(CollisionGuardTest, WithoutADroneInReachItIsThePlainArgmax) {
  Scene p = scene(Vec3(0, 3, 0));
  p.state.status[1] = AgentStatus::kLanded;
  EXPECT_EQ(act(p, preferring(Action::kStrafeLeft)), static_cast<int>(Action::kStrafeLeft));
  const Scene far = scene(Vec3(0, 5, 0));  // a strafe left ends 4.25 m away
  EXPECT_EQ(act(far, preferring(Action::kStrafeLeft)), static_cast<int>(Action::kStrafeLeft));
}

TEST(CollisionGuardTest, PredictsTheOtherDroneOneStepAhead) {
  // 3.5 m ahead: a forward move ends 2.75 m from it while it hovers, 1.75 m when it flies back
  // toward the drone at 1 m per step.
  Scene p = scene(Vec3(3.5, 0, 0));
  EXPECT_EQ(act(p, preferring(Action::kForwardLevel)), static_cast<int>(Action::kForwardLevel));
  p.state.vel[1] = Vec3(-1.0 / p.fleet.world.sim.dt, 0, 0);
  EXPECT_NE(act(p, preferring(Action::kForwardLevel)), static_cast<int>(Action::kForwardLevel));
}

TEST(CollisionGuardTest, WhenEveryMoveIsUnsafeItFliesTheFarthest) {
  const Scene p = scene(Vec3(1.0, 0, 0));  // every move ends within 1.75 m; backward farthest
  EXPECT_EQ(act(p, preferring(Action::kForwardLevel)), static_cast<int>(Action::kBackward));
}

// The guarded controllers on a dense corridor: the shipped fleet policy never hits its
// formation partner (unguarded: 18 partner collisions on this fleet), and the guarded route
// follower has far fewer collisions than the unguarded one.
TEST(CollisionGuardTest, GuardedControllersOnADenseCorridor) {
  const std::string src(UTM_SOURCE_DIR);
  const std::string file = src + "/scenarios/corridors/corridor_high.pbtxt";
  const Checkpoint ck = loadCheckpoint(src + "/policy/hero_fleet.ckpt");
  ASSERT_TRUE(ck.isSetNetwork());
  const FleetActor policy(*ck.set_policy, ck.normalizer);
  const scenario::CorridorScenario c = scenario::loadCorridor(file);
  scenario::CorridorOptions o;
  o.flights = 300;
  const Fleet f = scenario::buildCorridorFleet(c, c.seed(), o, file);
  int pairs = 0;
  for (int i = 0; i < f.size(); ++i) pairs += f.partner[i] > i ? 1 : 0;
  EXPECT_GT(pairs, 50);
  std::int64_t cooperative_collisions[3] = {0, 0, 0};
  int k = 0;
  for (const AvoidanceMode m :
       {AvoidanceMode::kFleet, AvoidanceMode::kGuard, AvoidanceMode::kNone}) {
    int partner_collisions = 0;
    const FleetRunResult r = runFleet(
        f, m, nullptr, 7,
        [&](const FleetSim& sim, const FleetController&) {
          for (const Contact& x : sim.state().contacts) {
            partner_collisions += f.partner[x.i] == x.j ? 1 : 0;
          }
        },
        DetectionMode::kGrid, InterceptorMode::kPursuit, nullptr, &policy);
    SCOPED_TRACE(avoidanceModeName(m));
    if (m != AvoidanceMode::kNone) EXPECT_EQ(partner_collisions, 0);
    EXPECT_GT(r.cooperative.flights_ended, 0);
    if (m == AvoidanceMode::kNone) {
      EXPECT_EQ(r.guarded_decisions, 0);
    } else {
      // The guard intervenes, but in a small share of the decisions.
      EXPECT_GT(r.guard_overrides, 0);
      EXPECT_LT(r.guard_overrides, r.guarded_decisions / 5);
    }
    cooperative_collisions[k++] = r.cooperative.collisions;
  }
  EXPECT_GT(cooperative_collisions[2], 50);
  EXPECT_LT(cooperative_collisions[0], cooperative_collisions[2] / 4);
  EXPECT_LT(cooperative_collisions[1], cooperative_collisions[2] / 4);
}

}  // namespace
}  // namespace utm::policy
