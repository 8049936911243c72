#include "utm/fleet_step.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "tests/utm/fleet_worlds.h"
#include "utm/actions.h"
#include "utm/step.h"

namespace utm {
namespace {

using testing::addCruiser;
using testing::addDrone;
using testing::addInterceptor;
using testing::emptyFleet;

// Runs the fleet with every drone flying forward-level (action 1) until done.
SeparationMetrics runForward(const Fleet& f, FleetSim& sim) {
  std::vector<int> actions(f.size(), 1);
  while (!sim.done()) {
    sim.sense();
    sim.advance(actions);
  }
  sim.finish();
  return sim.metrics();
}

TEST(FleetStepTest, SingleFlightDepartsLateAndLandsWithExactLengths) {
  Fleet f = emptyFleet();
  // Takeoff to 10 m (vertical), 30 m cruise east, vertical landing: 50 m nominal.
  addDrone(f, "a", FlightKind::kNonCooperative, Vec3(0, 0, 0), {Vec3(0, 0, 10), Vec3(30, 0, 10)},
           Vec3(30, 0, 0), /*depart=*/5);
  f.world.sim.goal_radius = 0.5;
  FleetSim sim(f, 1);
  std::vector<int> actions(1, 0);
  for (int k = 0; k < 5; ++k) {
    sim.sense();
    EXPECT_EQ(sim.state().status[0], AgentStatus::kScheduled) << k;
    EXPECT_EQ(sim.airborne(), 0);
    sim.advance(actions);
  }
  sim.sense();
  EXPECT_EQ(sim.state().status[0], AgentStatus::kFlying);
  // Route follower by hand: climb (0) on the takeoff leg, level (1) cruise, descend (2).
  int guard = 0;
  while (!sim.done() && guard++ < 1000) {
    const SimState& s = sim.state();
    const int wp = s.waypoint[0];
    actions[0] = wp == 0 ? 0 : (wp == 1 ? 1 : 2);
    sim.advance(actions);
    sim.sense();
  }
  sim.finish();
  const RunMetrics m = sim.metrics().Summary();
  EXPECT_EQ(sim.state().status[0], AgentStatus::kLanded);
  EXPECT_EQ(m.flights_ended, 1);
  EXPECT_EQ(m.goals_reached, 1);
  EXPECT_DOUBLE_EQ(m.goal_rate, 1.0);
  // 50 m at 0.75 m per step: flown within one step of nominal, efficiency ~ 1.
  EXPECT_NEAR(sim.metrics().flight(0).flown_length_m, 50.0, 0.76);
  EXPECT_NEAR(m.mean_path_efficiency, 1.0, 0.02);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.loss_events, 0);
}

TEST(FleetStepTest, HeadOnWithoutAvoidanceCollidesAndBothCrash) {
  Fleet f = emptyFleet();
  addCruiser(f, "east", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "west", FlightKind::kCooperative, Vec3(60, 0, 20), Vec3(-40, 0, 20));
  FleetSim sim(f, 1);
  const RunMetrics m = runForward(f, sim).Summary();
  EXPECT_EQ(m.collisions, 1);
  EXPECT_EQ(m.nmac_events, 1);
  EXPECT_EQ(m.loss_events, 1);
  EXPECT_EQ(m.conflicts, 1);
  EXPECT_EQ(sim.state().status[0], AgentStatus::kCrashed);
  EXPECT_EQ(sim.state().status[1], AgentStatus::kCrashed);
  EXPECT_EQ(m.goals_reached, 0);
  EXPECT_EQ(m.flights_ended, 2);
  EXPECT_DOUBLE_EQ(m.intrusion_prevention_rate, 0.0);
  EXPECT_GT(m.max_severity, 0.8);
}

TEST(FleetStepTest, FormationPairIsNotALossOfSeparation) {
  Fleet f = emptyFleet();
  const int a = addCruiser(f, "lead", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(60, 0, 20));
  const int b = addCruiser(f, "wing", FlightKind::kCooperative, Vec3(0, 3, 20), Vec3(60, 3, 20));
  f.partner[a] = b;
  f.partner[b] = a;
  FleetSim sim(f, 1);
  const RunMetrics m = runForward(f, sim).Summary();
  EXPECT_EQ(m.loss_events, 0);
  EXPECT_EQ(m.conflicts, 0);
  EXPECT_EQ(m.goals_reached, 2);
  // The same geometry without the partner link is one LoS event lasting the whole flight.
  Fleet g = f;
  g.partner = {-1, -1};
  FleetSim sim2(g, 1);
  const RunMetrics m2 = runForward(g, sim2).Summary();
  EXPECT_EQ(m2.loss_events, 1);
  EXPECT_GT(m2.los_pair_time_s, 7.0);
}

TEST(FleetStepTest, GeofenceClampIsAViolationEvent) {
  Fleet f = emptyFleet(Aabb{Vec3(-10, -10, 0), Vec3(50, 10, 30)});
  // Route leaves the box at x = 50: every step at the wall is clamped.
  addCruiser(f, "out", FlightKind::kNonCooperative, Vec3(40, 0, 20), Vec3(45, 0, 20));
  f.world.agents[0].route = {Vec3(80, 0, 20)};
  f.world.agents[0].goal = Vec3(80, 0, 20);
  f.max_steps = 30;
  FleetSim sim(f, 1);
  const RunMetrics m = runForward(f, sim).Summary();
  EXPECT_EQ(m.geofence_violations, 1);  // one event: the flag stays on while clamped
  EXPECT_EQ(m.goals_reached, 0);
  EXPECT_EQ(m.flights_ended, 1);  // ended by finish()
}

TEST(FleetStepTest, LeavingATubeIsAViolationEventWithoutClamping) {
  // L-shaped tube, 20 m wide; the airspace is its bounding box (y up to 90), so a drone flying
  // north off the first leg leaves the tube at y > 10 without touching a box face.
  const PolylineTube tube({Vec2(0, 0), Vec2(60, 0), Vec2(60, 80)}, 20.0, 0.0, 30.0);
  Fleet f = emptyFleet(tube.bounds());
  f.tube = tube;
  addCruiser(f, "out", FlightKind::kNonCooperative, Vec3(30, 0, 20), Vec3(30, 16, 20));
  addCruiser(f, "in", FlightKind::kNonCooperative, Vec3(60, 10, 20), Vec3(60, 70, 20));
  f.max_steps = 200;
  FleetSim sim(f, 1);
  const SeparationMetrics m = runForward(f, sim);
  EXPECT_EQ(m.Summary().geofence_violations, 1);
  EXPECT_EQ(m.flight(0).geofence_violations, 1);  // one event: flagged while outside
  EXPECT_GT(m.flight(0).geofence_time_s, 0.3);    // y = 10.5 .. 15 at 0.75 m per 0.1 s step
  EXPECT_EQ(m.flight(1).geofence_violations, 0);
  EXPECT_EQ(sim.state().geofence_hits[0], 0);  // never clamped at the bounding box
  EXPECT_EQ(m.Summary().goals_reached, 2);
}

TEST(FleetStepTest, InterceptorDeactivatesAfterOnePass) {
  Fleet f = emptyFleet();
  const int t =
      addCruiser(f, "target", FlightKind::kNonCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  // Interceptor head-on along the target's track, 2.5 m above it (its action frame faces the
  // target, so forward-level closes horizontally), climbing away once inside the 4 m pass
  // radius: one close pass without a collision.
  const int i = addInterceptor(f, "int", Vec3(60, 0, 22.5), t, Vec3(-100, 0, 22.5));
  FleetSim sim(f, 1);
  std::vector<int> actions(2, 1);
  int inactive_at = -1;
  for (int k = 0; k < 100 && !sim.done(); ++k) {
    sim.sense();
    actions[i] = sim.state().in_pass[i] ? static_cast<int>(Action::kForwardClimb)
                                        : static_cast<int>(Action::kForwardLevel);
    sim.advance(actions);
    if (inactive_at < 0 && sim.state().status[i] == AgentStatus::kInactive) inactive_at = k;
  }
  EXPECT_GT(inactive_at, 30);
  EXPECT_LT(inactive_at, 50);
  EXPECT_EQ(sim.state().passes[i], 1);
  EXPECT_EQ(sim.state().status[t], AgentStatus::kFlying);
  sim.finish();
  // Interceptors are not flights: only the target counts in flights_ended.
  EXPECT_EQ(sim.metrics().Summary().flights_ended, 1);
}

TEST(FleetStepTest, InterceptorFrameFacesItsOwnTargetNotWorldHero) {
  Fleet f = emptyFleet();
  const int t =
      addCruiser(f, "target", FlightKind::kNonCooperative, Vec3(0, 0, 20), Vec3(90, 0, 20));
  // A World::hero that is not the interceptor's target.
  f.world.hero = addCruiser(f, "hero", FlightKind::kCooperative, Vec3(0, 40, 20), Vec3(90, 40, 20));
  const int hero = f.world.hero;
  const int i = addInterceptor(f, "int", Vec3(30, -20, 22), t, Vec3(30, 0, 20));
  // The engine directly (a FleetSim requires world.hero = -1).
  SimState s = resetState(f.world, 1);
  std::vector<int> actions(f.size(), static_cast<int>(Action::kForwardLevel));
  for (int k = 0; k < 5; ++k) {
    const Vec3 r = referenceDirection(f.world, s, i);
    EXPECT_NEAR((r - (s.pos[t] - s.pos[i])).norm(), 0.0, 1e-12) << "step " << k;
    EXPECT_GT((r - (s.pos[hero] - s.pos[i])).norm(), 10.0);
    step(f.world, s, actions);
  }
  // Forward-level flew level toward the target: closer to it, same altitude.
  EXPECT_LT((s.pos[i] - s.pos[t]).norm(), (Vec3(30, -20, 22) - Vec3(0, 0, 20)).norm());
  EXPECT_DOUBLE_EQ(s.pos[i].z(), 22.0);
}

TEST(FleetStepTest, GridAndBruteForceRunsAreIdentical) {
  Fleet f = emptyFleet();
  for (int k = 0; k < 30; ++k) {
    addCruiser(f, "d" + std::to_string(k), FlightKind::kNonCooperative,
               Vec3(-100 + 7 * k, (k % 5) * 6.0 - 12, 20 + (k % 3)),
               Vec3(100 - 5 * k, 15 - (k % 7) * 5.0, 20), k % 4);
  }
  FleetSim a(f, 3, DetectionMode::kGrid), b(f, 3, DetectionMode::kBruteForce);
  const RunMetrics ma = runForward(f, a).Summary(), mb = runForward(f, b).Summary();
  EXPECT_EQ(ma.conflicts, mb.conflicts);
  EXPECT_EQ(ma.loss_events, mb.loss_events);
  EXPECT_EQ(ma.collisions, mb.collisions);
  EXPECT_DOUBLE_EQ(ma.los_pair_time_s, mb.los_pair_time_s);
  EXPECT_GT(ma.conflicts, 0);
}

TEST(FleetStepTest, ValidateRejectsInconsistentFleets) {
  Fleet f = emptyFleet();
  addCruiser(f, "a", FlightKind::kInterceptor, Vec3(0, 0, 20), Vec3(10, 0, 20));
  EXPECT_THROW(f.validate(), std::invalid_argument);  // interceptor without target
  f.world.agents[0].target = 0;
  EXPECT_THROW(f.validate(), std::invalid_argument);  // chasing itself
  f.world.agents[0].target = -1;
  f.kind[0] = FlightKind::kCooperative;
  EXPECT_THROW(f.validate(), std::invalid_argument);  // role Adversary, not an interceptor
  f.world.agents[0].role = Role::kHero;
  f.validate();
  f.partner[0] = 0;
  EXPECT_THROW(FleetSim(f, 1), std::invalid_argument);
}

}  // namespace
}  // namespace utm

namespace utm {
namespace {

TEST(FleetStepTest, SweptCollisionBetweenEndpointsIsCountedOnce) {
  // Head-on 1.4 m apart laterally with 0.8 m moves: sampled at the end of each step the pair is
  // never closer than 1.6 m, but the segments of the passing step come within 1.4 m.
  Fleet f = emptyFleet();
  f.world.sim.move_delta = 0.8;
  addCruiser(f, "east", FlightKind::kCooperative, Vec3(-20.4, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "west", FlightKind::kCooperative, Vec3(20.4, 1.4, 20), Vec3(-100, 1.4, 20));
  FleetSim sim(f, 1);
  const RunMetrics m = runForward(f, sim).Summary();
  EXPECT_EQ(m.collisions, 1);
  EXPECT_EQ(m.nmac_events, 1);
  EXPECT_EQ(sim.state().status[0], AgentStatus::kCrashed);
  EXPECT_EQ(sim.state().status[1], AgentStatus::kCrashed);
  EXPECT_GE((sim.state().pos[1] - sim.state().pos[0]).norm(), 1.6);
  EXPECT_EQ(m.goals_reached, 0);
}

// Per-id trace of a fleet flown forward-level (the nominal routes) for its whole run.
std::map<std::string, std::vector<Vec3>> traceById(const Fleet& f) {
  FleetSim sim(f, 9);
  std::map<std::string, std::vector<Vec3>> trace;
  std::vector<int> actions(f.size(), 1);
  while (!sim.done()) {
    sim.sense();
    sim.advance(actions);
    for (int i = 0; i < f.size(); ++i) {
      trace[f.world.agents[i].id].push_back(sim.state().pos[i] + sim.state().gps_error[i]);
    }
  }
  sim.finish();
  for (int i = 0; i < f.size(); ++i) {
    const FlightMetrics& fm = sim.metrics().flight(i);
    trace[f.world.agents[i].id].push_back(
        Vec3(fm.collisions, fm.loss_events, fm.reached_goal ? 1.0 : 0.0));
  }
  return trace;
}

TEST(FleetStepTest, PermutingTheFlightsChangesNothing) {
  Fleet f = emptyFleet();
  f.world.sensors.gps_sigma = 0.05;
  for (int k = 0; k < 12; ++k) {
    addCruiser(f, "d" + std::to_string(k), FlightKind::kCooperative,
               Vec3(-60 + 9 * k, (k % 4) * 4.0 - 6, 20 + (k % 2)),
               Vec3(60 - 7 * k, 10 - (k % 5) * 4.0, 20), k % 3);
  }
  addInterceptor(f, "i0", Vec3(0, 30, 20), 2, Vec3(0, 0, 20));
  f.partner[4] = 5;
  f.partner[5] = 4;
  // The reversed fleet: slot k holds drone n-1-k, with partner and target indices remapped.
  const int n = f.size();
  Fleet g = f;
  for (int k = 0; k < n; ++k) {
    const int from = n - 1 - k;
    g.world.agents[k] = f.world.agents[from];
    g.kind[k] = f.kind[from];
    g.partner[k] = f.partner[from] < 0 ? -1 : n - 1 - f.partner[from];
    const int t = f.world.agents[from].target;
    g.world.agents[k].target = t < 0 ? -1 : n - 1 - t;
  }
  const auto a = traceById(f), b = traceById(g);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [id, ta] : a) {
    ASSERT_TRUE(b.contains(id)) << id;
    EXPECT_EQ(ta, b.at(id)) << id;  // bit-identical per drone
  }
}

}  // namespace
}  // namespace utm
