#include "policy/mvp_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "policy/fleet_controller.h"
#include "tests/policy/closed_loop.h"
#include "tests/utm/fleet_worlds.h"
#include "utm/actions.h"

namespace utm::policy {
namespace {

using utm::testing::addCruiser;
using utm::testing::emptyFleet;

TEST(MvpResolutionTest, HeadOnSidestepsToTheLeft) {
  const ConflictParams p;
  MvpOptions o;
  o.vertical = false;
  // Own flies east at 7.5 m/s, intruder 40 m ahead flying west: relative velocity -15 m/s.
  const Vec3 dv = mvpResolution(p, o, Vec3(40, 0, 0), Vec3(-15, 0, 0), +1);
  EXPECT_NEAR(dv.x(), 0.0, 1e-9);
  EXPECT_GT(dv.y(), 0.0);  // north = left of an east heading
  EXPECT_DOUBLE_EQ(dv.z(), 0.0);
  // The intruder, seen from its own side, also turns to its left (south, heading west).
  const Vec3 dv2 = mvpResolution(p, o, Vec3(-40, 0, 0), Vec3(15, 0, 0), -1);
  EXPECT_LT(dv2.y(), 0.0);
  // Magnitude: the tangent-line push over t_cpa = 40 / 15 s.
  const double r = 11.0, t = 40.0 / 15.0;
  const double erratum = std::cos(std::asin(r / 40.0) - std::asin(1e-3 * r / 40.0));
  EXPECT_NEAR(dv.y(), (r / erratum - 1e-3 * r) / t, 1e-9);
}

TEST(MvpResolutionTest, OffsetEncounterPushesTheCpaOutward) {
  const ConflictParams p;
  MvpOptions o;
  // Intruder passes 4 m to the north of the ownship at CPA: push south, away from it.
  const Vec3 dv = mvpResolution(p, o, Vec3(30, 4, 0), Vec3(-15, 0, 0), +1);
  EXPECT_LT(dv.y(), 0.0);
  EXPECT_NEAR(dv.x(), 0.0, 1e-9);
  // Vertical: intruder 2 m above -> descend.
  const Vec3 dvz = mvpResolution(p, o, Vec3(30, 4, 2), Vec3(-15, 0, 0), +1);
  EXPECT_LT(dvz.z(), 0.0);
  // Diverging pair: t clamps to min_tcpa_s; CPA outside the zone -> no horizontal change.
  const Vec3 far = mvpResolution(p, o, Vec3(30, 20, 0), Vec3(15, 0, 0), +1);
  EXPECT_DOUBLE_EQ(far.x(), 0.0);
  EXPECT_DOUBLE_EQ(far.y(), 0.0);
}

// Flies two drones closed loop with the given mode; returns the smallest horizontal distance
// and counts each drone's strafe-left (3) and strafe-right (4) actions.
struct Outcome {
  double min_distance = 1e9;
  int left[2] = {0, 0};
  int right[2] = {0, 0};
  int first_avoidance[2] = {-1, -1};  // first action other than forward-level
  RunMetrics metrics;
};

Outcome fly(const Fleet& f, AvoidanceMode mode) {
  FleetSim sim(f, 1);
  FleetController c(f, mode);
  std::vector<int> actions(f.size(), 1);
  Outcome out;
  while (!sim.done()) {
    sim.sense();
    c.decide(sim, actions);
    const SimState& s = sim.state();
    if (s.flying(0) && s.flying(1)) {
      out.min_distance = std::min(out.min_distance, (s.pos[0] - s.pos[1]).norm());
      for (int k = 0; k < 2; ++k) {
        out.left[k] += actions[k] == static_cast<int>(Action::kStrafeLeft);
        out.right[k] += actions[k] == static_cast<int>(Action::kStrafeRight);
        if (out.first_avoidance[k] < 0 && actions[k] != static_cast<int>(Action::kForwardLevel)) {
          out.first_avoidance[k] = actions[k];
        }
      }
    }
    sim.advance(actions);
  }
  sim.finish();
  out.metrics = sim.metrics().Summary();
  return out;
}

TEST(MvpControllerTest, ResolvesAHeadOnEncounterBySidesteppingLeft) {
  Fleet f = emptyFleet();
  addCruiser(f, "east", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "west", FlightKind::kCooperative, Vec3(60, 0, 20), Vec3(-100, 0, 20));
  const Outcome none = fly(f, AvoidanceMode::kNone);
  EXPECT_EQ(none.metrics.collisions, 1);
  const Outcome mvp = fly(f, AvoidanceMode::kMvpMoves);
  EXPECT_EQ(mvp.metrics.collisions, 0);
  EXPECT_EQ(mvp.metrics.nmac_events, 0);
  EXPECT_GT(mvp.min_distance, ConflictParams{}.nmac_radius_m);
  // The manoeuvre: both sidestep to their own left, never to the right.
  EXPECT_GT(mvp.left[0], 0);
  EXPECT_GT(mvp.left[1], 0);
  EXPECT_EQ(mvp.right[0], 0);
  EXPECT_EQ(mvp.right[1], 0);
  EXPECT_EQ(mvp.metrics.goals_reached, 2);
}

// A Hero + Friend formation (3 m apart, inside each other's protected zone) meets a
// non-cooperative drone head-on: the pair resolves as one, manoeuvring in parallel, so the
// partners keep their spacing and nobody collides.
TEST(MvpControllerTest, FormationPairResolvesAsOne) {
  const Fleet f = utm::testing::formationMeetsIntruder();
  const Outcome none = fly(f, AvoidanceMode::kNone);
  EXPECT_GE(none.metrics.collisions, 1);
  const Outcome mvp = fly(f, AvoidanceMode::kMvpMoves);
  EXPECT_EQ(mvp.metrics.collisions, 0);
  EXPECT_GT(mvp.min_distance, 2.5);  // partners: the 3 m formation is kept
  EXPECT_GT(mvp.left[0] + mvp.right[0], 0);
  EXPECT_EQ(mvp.left[0], mvp.left[1]);
  EXPECT_EQ(mvp.right[0], mvp.right[1]);
  EXPECT_EQ(mvp.metrics.goals_reached, 3);
}

TEST(MvpControllerTest, ResolvesACrossingEncounterByPassingBehind) {
  Fleet f = emptyFleet();
  // Own flies east; a non-cooperative intruder comes from the south (own's right) flying north
  // and reaches the crossing point (0, 0) 1 s before the ownship: without avoidance they pass
  // within 7.5 m (LoS). The whole resolution is the ownship's.
  addCruiser(f, "east", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "north", FlightKind::kNonCooperative, Vec3(0, -52.5, 20), Vec3(0, 100, 20));
  const Outcome none = fly(f, AvoidanceMode::kNone);
  EXPECT_EQ(none.metrics.loss_events, 1);
  const Outcome mvp = fly(f, AvoidanceMode::kMvpMoves);
  EXPECT_EQ(mvp.metrics.collisions, 0);
  EXPECT_EQ(mvp.metrics.nmac_events, 0);
  EXPECT_GT(mvp.min_distance, none.min_distance);
  // Expected MVP manoeuvre: the CPA lies ahead-left (the intruder crosses first), so the
  // ownship is pushed to its right, behind the intruder's tail; the pair is level without
  // relative climb, so the ownship (lower index) also climbs: the first move is one of the two.
  EXPECT_TRUE(mvp.first_avoidance[0] == static_cast<int>(Action::kStrafeRight) ||
              mvp.first_avoidance[0] == static_cast<int>(Action::kForwardClimb))
      << mvp.first_avoidance[0];
  EXPECT_GT(mvp.right[0], mvp.left[0]);
  EXPECT_EQ(mvp.left[1] + mvp.right[1], 0);  // the non-cooperative drone never avoids
  EXPECT_EQ(mvp.metrics.goals_reached, 2);
}

TEST(MvpControllerTest, WithoutConflictsFollowsTheRoute) {
  Fleet f = emptyFleet();
  addCruiser(f, "a", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(50, 0, 20));
  addCruiser(f, "b", FlightKind::kCooperative, Vec3(0, 150, 20), Vec3(50, 150, 20));
  FleetSim sim(f, 1);
  sim.sense();
  MvpController mvp(f.conflict);
  std::vector<int> actions(2, -1);
  const std::vector<std::uint8_t> apply(2, 1);
  mvp.decide(f.world, sim.state(), sim.encounters(), apply, f.partner, actions);
  EXPECT_EQ(actions[0], routeFollowAction(f.world, sim.state(), 0));
  EXPECT_EQ(actions[1], routeFollowAction(f.world, sim.state(), 1));
  EXPECT_EQ(mvp.lastResolution(0), Vec3::Zero());
}

// Full-strength MVP: velocity commands, bounded by the scenario's envelope.
struct VelocityOutcome {
  double min_distance = 1e9;
  double max_horizontal_speed = 0.0;
  double max_speed_change = 0.0;  // largest |v_k - v_{k-1}| of a velocity drone [m/s]
  RunMetrics metrics;
};

VelocityOutcome flyVelocity(const Fleet& fleet) {
  std::vector<Vec3> last(fleet.size(), Vec3::Zero());
  VelocityOutcome out;
  out.metrics = utm::testing::flyClosedLoop(
      fleet, AvoidanceMode::kMvp, [&](const Fleet& f, const SimState& s) {
        for (int i = 0; i < f.size(); ++i) {
          if (!s.flying(i) || f.world.agents[i].action_mode != ActionMode::kVelocity) continue;
          out.max_horizontal_speed =
              std::max(out.max_horizontal_speed, std::hypot(s.vel[i].x(), s.vel[i].y()));
          out.max_speed_change = std::max(out.max_speed_change, (s.vel[i] - last[i]).norm());
          last[i] = s.vel[i];
        }
        if (s.flying(0) && s.flying(1)) {
          out.min_distance = std::min(out.min_distance, (s.pos[0] - s.pos[1]).norm());
        }
      });
  return out;
}

TEST(MvpControllerTest, VelocityMvpResolvesHeadOnAndCrossingWithinTheEnvelope) {
  for (const bool crossing : {false, true}) {
    Fleet f = emptyFleet();
    addCruiser(f, "east", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(100, 0, 20));
    if (crossing) {
      addCruiser(f, "north", FlightKind::kNonCooperative, Vec3(0, -52.5, 20), Vec3(0, 100, 20));
    } else {
      addCruiser(f, "west", FlightKind::kCooperative, Vec3(60, 0, 20), Vec3(-100, 0, 20));
    }
    const VelocityOutcome mvp = flyVelocity(f);
    const VelocityLimits& lim = f.world.sim.velocity;
    EXPECT_EQ(mvp.metrics.collisions, 0) << crossing;
    EXPECT_EQ(mvp.metrics.nmac_events, 0) << crossing;
    EXPECT_EQ(mvp.metrics.goals_reached, 2) << crossing;
    EXPECT_GT(mvp.min_distance, ConflictParams{}.nmac_radius_m) << crossing;
    EXPECT_LE(mvp.max_horizontal_speed, lim.max_speed + 1e-9);
    EXPECT_LE(mvp.max_speed_change, lim.max_accel * f.world.sim.dt + 1e-9);
  }
}

TEST(MvpControllerTest, FleetControllerRejectsAFleetNotConfiguredForItsMode) {
  Fleet f = emptyFleet();
  addCruiser(f, "a", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(50, 0, 20));
  EXPECT_THROW(FleetController(f, AvoidanceMode::kMvp), std::invalid_argument);
  EXPECT_NO_THROW(FleetController(configureFleet(f, AvoidanceMode::kMvp), AvoidanceMode::kMvp));
  EXPECT_THROW(FleetController(configureFleet(f, AvoidanceMode::kMvp), AvoidanceMode::kNone),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::policy

namespace utm::policy {
namespace {

TEST(MvpResolutionTest, LevelPairWithoutRelativeClimbTakesOppositeVerticalSenses) {
  const ConflictParams p;
  const MvpOptions o;
  // Head-on on one cruise layer: d_z = v_z = 0. The tie-break gives opposite senses.
  const Vec3 low = mvpResolution(p, o, Vec3(40, 0, 0), Vec3(-15, 0, 0), +1);
  const Vec3 high = mvpResolution(p, o, Vec3(-40, 0, 0), Vec3(15, 0, 0), -1);
  const double t = 40.0 / 15.0;
  EXPECT_NEAR(low.z(), 5.5 / t, 1e-9);  // H' = 1.1 * 5 m over t_cpa
  EXPECT_NEAR(high.z(), -5.5 / t, 1e-9);
  // Level, but the intruder climbs relative to the ownship: descend, whatever the tie-break.
  EXPECT_LT(mvpResolution(p, o, Vec3(40, 0, 0), Vec3(-15, 0, 1), +1).z(), 0.0);
  EXPECT_GT(mvpResolution(p, o, Vec3(-40, 0, 0), Vec3(15, 0, -1), +1).z(), 0.0);
  // Vertical separation decides first: the intruder 2 m above -> descend.
  EXPECT_LT(mvpResolution(p, o, Vec3(40, 0, 2), Vec3(-15, 0, 0), +1).z(), 0.0);
  // Without the vertical component, nothing vertical.
  MvpOptions flat;
  flat.vertical = false;
  EXPECT_DOUBLE_EQ(mvpResolution(p, flat, Vec3(40, 0, 0), Vec3(-15, 0, 0), +1).z(), 0.0);
}

// Flies the velocity-commanded drones of `f` on their route velocity (others on their route
// action) for `steps` steps, so that every drone has its cruise velocity.
void cruise(FleetSim& sim, int steps) {
  const Fleet& f = sim.fleet();
  std::vector<int> actions(f.size(), 1);
  std::vector<Vec3> velocities(f.size(), Vec3::Zero());
  for (int k = 0; k < steps; ++k) {
    sim.sense();
    for (int i = 0; i < f.size(); ++i) {
      actions[i] = routeFollowAction(f.world, sim.state(), i);
      velocities[i] = routeFollowVelocity(f.world, sim.state(), i);
    }
    sim.advance(actions, velocities);
  }
  sim.sense();
}

TEST(MvpControllerTest, VelocityMvpSumsEveryConflictPairAndSplitsLevelPairsVertically) {
  Fleet fleet = emptyFleet();
  addCruiser(fleet, "own", FlightKind::kCooperative, Vec3(-50, 0, 20), Vec3(150, 0, 20));
  addCruiser(fleet, "head-on", FlightKind::kCooperative, Vec3(50, 2, 20), Vec3(-150, 2, 20));
  addCruiser(fleet, "crossing", FlightKind::kNonCooperative, Vec3(0, -48, 21), Vec3(0, 150, 21));
  const Fleet f = configureFleet(fleet, AvoidanceMode::kMvp);
  FleetSim sim(f, 1);
  cruise(sim, 12);
  const SimState& s = sim.state();
  MvpController mvp(f.conflict);
  const std::vector<std::uint8_t> apply = {1, 1, 0};
  std::vector<int> actions(3, 1);
  std::vector<Vec3> velocities(3, Vec3::Zero());
  mvp.decide(f.world, s, sim.encounters(), apply, f.partner, actions, velocities);
  // Drone 0 is in conflict with both others; its change is the sum of both resolutions.
  Vec3 sum = Vec3::Zero();
  int conflicts = 0;
  for (const PairEncounter& e : sim.encounters()) {
    if (!e.conflict() || e.i != 0) continue;
    ++conflicts;
    sum += mvpResolution(f.conflict, {}, s.pos[e.j] - s.pos[0], s.vel[e.j] - s.vel[0], +1);
  }
  ASSERT_EQ(conflicts, 2);
  EXPECT_LT((mvp.lastResolution(0) - sum).norm(), 1e-12);
  // The level head-on pair (0, 1): the lower index climbs, the higher descends.
  const Vec3 only01 = mvpResolution(f.conflict, {}, s.pos[1] - s.pos[0], s.vel[1] - s.vel[0], +1);
  EXPECT_GT(only01.z(), 0.0);
  EXPECT_LT(mvp.lastResolution(1).z(), 0.0);
  // Command in conflict: route-following velocity + the summed change.
  const Vec3 route = routeFollowVelocity(f.world, s, 0);
  EXPECT_LT((velocities[0] - (route + mvp.lastResolution(0))).norm(), 1e-12);
}

// A cooperative drone and a non-cooperative one pass head-on, 4 m apart laterally: once MVP has
// moved the predicted CPA out of the zone the conflict ends, but the pair is not yet past its
// CPA, so the drone keeps the horizontal change of its last conflict step (no return to the
// plain route) with no vertical change until it is; afterwards it follows the route again.
TEST(MvpControllerTest, VelocityMvpHoldsUntilPastTheClosestPointOfApproach) {
  Fleet fleet = emptyFleet();
  addCruiser(fleet, "own", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(150, 0, 20));
  addCruiser(fleet, "intruder", FlightKind::kNonCooperative, Vec3(60, 4, 20), Vec3(-150, 4, 20));
  const Fleet f = configureFleet(fleet, AvoidanceMode::kMvp);
  FleetSim sim(f, 1);
  MvpController mvp(f.conflict);
  const std::vector<std::uint8_t> apply = {1, 0};
  std::vector<int> actions(2, 1);
  std::vector<Vec3> velocities(2, Vec3::Zero());
  int conflict_steps = 0, held = 0, releases = 0;
  bool resolving_before = false;
  Vec3 last_change = Vec3::Zero();  // horizontal change of the last conflict step
  while (!sim.done()) {
    sim.sense();
    const SimState& s = sim.state();
    actions[1] = routeFollowAction(f.world, s, 1);
    mvp.decide(f.world, s, sim.encounters(), apply, f.partner, actions, velocities);
    if (!s.flying(0)) break;
    bool conflict = false;
    for (const PairEncounter& e : sim.encounters()) conflict |= e.conflict();
    const bool resolving = !mvp.resolvingPairs().empty();
    const Vec3 route = routeFollowVelocity(f.world, s, 0);
    conflict_steps += conflict;
    if (conflict) last_change = Vec3(mvp.lastResolution(0).x(), mvp.lastResolution(0).y(), 0.0);
    if (resolving && !conflict) {
      ++held;
      EXPECT_NE(last_change, Vec3::Zero());
      EXPECT_LT((velocities[0] - (route + last_change)).norm(), 1e-12);
      EXPECT_DOUBLE_EQ(velocities[0].z(), route.z());  // no vertical command
    }
    if (!resolving) {
      EXPECT_EQ(velocities[0], route);
      if (resolving_before) {
        ++releases;
        // Released only past the CPA and out of LoS.
        const Vec3 d = s.pos[1] - s.pos[0], v = s.vel[1] - s.vel[0];
        EXPECT_GE(d.x() * v.x() + d.y() * v.y(), 0.0);
        EXPECT_TRUE(std::hypot(d.x(), d.y()) >= f.conflict.protected_radius_m ||
                    std::abs(d.z()) >= f.conflict.protected_half_height_m);
      }
    }
    resolving_before = resolving;
    sim.advance(actions, velocities);
  }
  sim.finish();
  EXPECT_GT(conflict_steps, 0);
  EXPECT_GT(held, 0);
  EXPECT_EQ(releases, 1);
  EXPECT_EQ(sim.metrics().Summary().collisions, 0);
  EXPECT_EQ(sim.metrics().Summary().nmac_events, 0);
}

}  // namespace
}  // namespace utm::policy
