#include "utm/separation_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "utm/conflict_detector.h"

namespace utm {
namespace {

namespace ef = encounter_flag;

PairEncounter Enc(std::int32_t i, std::int32_t j, std::uint8_t flags, double severity = 0.0) {
  PairEncounter e;
  e.i = i;
  e.j = j;
  e.flags = flags;
  e.severity = severity;
  return e;
}

constexpr std::uint8_t kC = ef::kConflict;
constexpr std::uint8_t kL = ef::kConflict | ef::kLoss;
constexpr std::uint8_t kN = ef::kConflict | ef::kLoss | ef::kNmac;
constexpr std::uint8_t kX = ef::kConflict | ef::kLoss | ef::kNmac | ef::kCollision;

TEST(SeparationMetricsTest, EmptyRunDefaults) {
  const SeparationMetrics m(3);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.conflicts, 0);
  EXPECT_EQ(r.loss_events, 0);
  EXPECT_EQ(r.intrusion_prevention_rate, 1.0);  // no conflicts: nothing left unprevented
  EXPECT_EQ(r.mean_severity, 0.0);
  EXPECT_EQ(r.goal_rate, 0.0);
  EXPECT_TRUE(std::isnan(r.mean_path_efficiency));
  EXPECT_TRUE(std::isnan(r.mean_delay_s));
  EXPECT_EQ(r.flights, 3);
  EXPECT_TRUE(std::isnan(m.flight(0).path_efficiency));
}

// Flights 0 and 1 are the group; 2 and 3 are not. 0-1 collide (a member pair counts for both),
// 1-2 lose separation, 2-3 collide (no member: not in the group's totals).
TEST(SeparationMetricsTest, GroupTotalsSumTheMembersFlights) {
  SeparationMetrics m(4);
  const double dt = 0.5;
  const std::vector<PairEncounter> a = {Enc(1, 2, kL, 0.4)};
  m.Step(a, dt);
  const std::vector<PairEncounter> b = {Enc(0, 1, kX, 1.0), Enc(2, 3, kX, 1.0)};
  m.Step(b, dt);
  m.EndFlight(0, {});
  FlightResult goal;
  goal.reached_goal = true;
  m.EndFlight(1, goal);
  m.EndFlight(3, goal);
  const std::vector<std::uint8_t> member = {1, 1, 0};  // slot 3 lies past the mask
  const FlightGroupTotals g = m.GroupTotals(member);
  EXPECT_EQ(g.flights, 2);
  EXPECT_EQ(g.flights_ended, 2);
  EXPECT_EQ(g.goals_reached, 1);
  EXPECT_EQ(g.collisions, 2);
  EXPECT_EQ(g.nmac_events, 2);
  EXPECT_EQ(g.loss_events, 3);  // 0: the collision; 1: the LoS with 2, then the collision
  EXPECT_DOUBLE_EQ(g.los_time_s, 1.5);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.collisions, 2);
  const FlightGroupTotals none = m.GroupTotals({});
  EXPECT_EQ(none.flights, 0);
  EXPECT_EQ(none.collisions, 0);
}

TEST(SeparationMetricsTest, LossEnteringAndExitingCountsOneEventAndItsTime) {
  SeparationMetrics m;
  const double dt = 0.1;
  m.Step({}, dt);
  const std::vector<PairEncounter> c = {Enc(0, 1, kC)};
  m.Step(c, dt);
  for (const double sev : {0.2, 0.5, 0.3}) {
    const std::vector<PairEncounter> l = {Enc(0, 1, kL, sev)};
    m.Step(l, dt);
  }
  m.Step(c, dt);  // LoS ends, conflict continues
  m.Step({}, dt);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.steps, 7);
  EXPECT_DOUBLE_EQ(r.time_s, 0.7);
  EXPECT_EQ(r.conflicts, 1);
  EXPECT_EQ(r.loss_events, 1);
  EXPECT_EQ(r.nmac_events, 0);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_NEAR(r.los_pair_time_s, 3 * dt, 1e-12);  // steps x dt
  EXPECT_NEAR(r.los_flight_time_s, 2 * 3 * dt, 1e-12);
  EXPECT_NEAR(m.flight(0).los_time_s, 3 * dt, 1e-12);
  EXPECT_NEAR(m.flight(1).los_time_s, 3 * dt, 1e-12);
  EXPECT_DOUBLE_EQ(r.max_severity, 0.5);
  EXPECT_DOUBLE_EQ(r.mean_severity, 0.5);  // one event, peak 0.5
  EXPECT_DOUBLE_EQ(r.intrusion_prevention_rate, 0.0);
  EXPECT_EQ(m.flight(0).loss_events, 1);
  EXPECT_EQ(m.flight(1).conflicts, 1);
  EXPECT_DOUBLE_EQ(m.flight(1).max_severity, 0.5);
}

TEST(SeparationMetricsTest, ReEntryAndSeveralPairsCountSeparately) {
  SeparationMetrics m;
  const double dt = 0.5;
  std::vector<std::vector<PairEncounter>> steps = {
      {Enc(0, 1, kL, 0.4), Enc(2, 5, kC)},
      {Enc(0, 1, kC), Enc(2, 5, kC)},            // 0-1 leaves LoS within its conflict
      {Enc(0, 1, kL, 0.1), Enc(2, 5, kC)},       // ... and re-enters: second LoS event
      {Enc(0, 1, kL, 0.2), Enc(0, 2, kL, 0.9)},  // 2-5 resolved; 0-2 enters directly in LoS
      {},
      {Enc(2, 5, kC)},  // 2-5 again: second conflict event
  };
  for (const auto& s : steps) m.Step(s, dt);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.conflicts, 4);    // 0-1, 2-5, 0-2, 2-5
  EXPECT_EQ(r.loss_events, 3);  // 0-1 twice, 0-2 once
  EXPECT_NEAR(r.intrusion_prevention_rate, 1.0 - 3.0 / 4.0, 1e-15);
  EXPECT_NEAR(r.los_pair_time_s, 4 * dt, 1e-12);
  // Drone 0 is in LoS at steps 0, 2, 3 (twice at step 3 but counted once).
  EXPECT_NEAR(m.flight(0).los_time_s, 3 * dt, 1e-12);
  EXPECT_NEAR(m.flight(2).los_time_s, 1 * dt, 1e-12);
  EXPECT_EQ(m.flight(5).los_time_s, 0.0);
  EXPECT_EQ(m.flight(5).conflicts, 2);
  EXPECT_EQ(m.flight(0).loss_events, 3);
  EXPECT_DOUBLE_EQ(r.max_severity, 0.9);
  EXPECT_NEAR(r.mean_severity, (0.4 + 0.2 + 0.9) / 3.0, 1e-15);  // per-event peaks
  EXPECT_EQ(m.num_flights(), 6u);
}

TEST(SeparationMetricsTest, EventsOfAPairEndEvenWhileLaterPairsContinue) {
  SeparationMetrics m;
  const std::vector<std::vector<PairEncounter>> steps = {
      {Enc(0, 1, kL, 0.6), Enc(3, 4, kL, 0.2)},
      {Enc(3, 4, kL, 0.2)},                      // 0-1 gone, 3-4 continues
      {Enc(0, 1, kL, 0.4), Enc(3, 4, kL, 0.1)},  // 0-1 again: a new event with its own peak
  };
  for (const auto& s : steps) m.Step(s, 0.1);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.loss_events, 3);
  EXPECT_EQ(r.conflicts, 3);
  EXPECT_NEAR(r.mean_severity, (0.6 + 0.2 + 0.4) / 3.0, 1e-15);
  EXPECT_NEAR(r.los_pair_time_s, 5 * 0.1, 1e-12);
}

TEST(SeparationMetricsTest, IprCanBeNegativeWhenOneConflictHoldsSeveralIntrusions) {
  SeparationMetrics m;
  for (int k = 0; k < 6; ++k) {
    const std::vector<PairEncounter> s = {Enc(3, 4, k % 2 == 0 ? kL : kC, 0.1)};
    m.Step(s, 0.1);
  }
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.conflicts, 1);
  EXPECT_EQ(r.loss_events, 3);
  EXPECT_DOUBLE_EQ(r.intrusion_prevention_rate, -2.0);
}

TEST(SeparationMetricsTest, CollisionsAndNmacCountEntries) {
  SeparationMetrics m;
  const std::vector<std::vector<PairEncounter>> steps = {
      {Enc(0, 1, kN, 0.7)},
      {Enc(0, 1, kX, 0.95), Enc(1, 2, kX, 0.99)},
      {Enc(0, 1, kX, 0.97), Enc(1, 2, kX, 0.99)},  // still colliding: no new events
      {Enc(0, 1, kN, 0.8)},
      {Enc(0, 1, kX, 0.9)},  // collides again
  };
  for (const auto& s : steps) m.Step(s, 0.1);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.collisions, 3);
  EXPECT_EQ(r.nmac_events, 2);  // 0-1 stays in NMAC throughout; 1-2 enters once
  EXPECT_EQ(r.loss_events, 2);
  EXPECT_EQ(m.flight(1).collisions, 3);
  EXPECT_EQ(m.flight(2).collisions, 1);
  EXPECT_EQ(m.flight(0).collisions, 2);
  EXPECT_NEAR(r.mean_severity, (0.97 + 0.99) / 2, 1e-15);  // open events count too
}

TEST(SeparationMetricsTest, HeadOnPassThroughTheDetector) {
  // Two drones head-on at 7.5 m/s each on the same line, 100.75 m apart: separation after step
  // k is 100.75 - 1.5 k, never within 0.25 m of a threshold at a sample.
  ConflictDetector detector;  // R 10, H 5, NMAC 4 / 2, collision 1.5, look-ahead 10 s
  SeparationMetrics m(2);
  const double dt = 0.1;
  int los_steps = 0, collision_steps = 0, nmac_steps = 0;
  std::vector<Vec3> p(2), v = {Vec3(7.5, 0, 0), Vec3(-7.5, 0, 0)};
  for (int k = 0; k < 100; ++k) {
    p[0] = Vec3(0.75 * k, 0, 30);
    p[1] = Vec3(100.75 - 0.75 * k, 0, 30);
    const auto e = detector.Detect(p, v, {});
    for (const PairEncounter& x : e) {
      los_steps += x.loss();
      collision_steps += x.collision();
      nmac_steps += x.nmac();
    }
    m.Step(e, dt);
  }
  EXPECT_EQ(los_steps, 13);       // |s| < 10 for k = 61..73
  EXPECT_EQ(nmac_steps, 5);       // |s| < 4 for k = 65..69
  EXPECT_EQ(collision_steps, 2);  // |s| < 1.5 for k = 67, 68
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.conflicts, 1);
  EXPECT_EQ(r.loss_events, 1);
  EXPECT_EQ(r.nmac_events, 1);
  EXPECT_EQ(r.collisions, 1);
  EXPECT_NEAR(r.los_pair_time_s, 13 * dt, 1e-9);
  EXPECT_NEAR(m.flight(0).los_time_s, 13 * dt, 1e-9);
  EXPECT_NEAR(r.max_severity, 1.0 - 0.25 / 10.0, 1e-9);  // at s = 0.25 m, same altitude
  EXPECT_NEAR(r.mean_severity, r.max_severity, 1e-15);
  EXPECT_DOUBLE_EQ(r.intrusion_prevention_rate, 0.0);
}

TEST(SeparationMetricsTest, ConflictResolvedByClimbingIsPreventedIntrusion) {
  // Head-on at the same altitude, 150 m apart: a conflict from the first step. Drone 1 then
  // climbs at 1 m/s: it is > 5 m higher before the horizontal distance falls below 10 m, so the
  // pair passes at a vertical offset without LoS.
  ConflictDetector detector;
  SeparationMetrics m;
  const double dt = 0.1;
  std::vector<Vec3> p = {Vec3(0, 0, 30), Vec3(150, 0, 30)};
  std::vector<Vec3> v = {Vec3(7.5, 0, 0), Vec3(-7.5, 0, 0)};
  bool first_conflict = false;
  double min_vertical_at_pass = 1e9;
  for (int k = 0; k < 200; ++k) {
    const auto e = detector.Detect(p, v, {});
    if (k == 0) first_conflict = e.size() == 1 && e[0].conflict() && !e[0].loss();
    if (std::abs(p[1].x() - p[0].x()) < 10.0) {
      min_vertical_at_pass = std::min(min_vertical_at_pass, p[1].z() - p[0].z());
    }
    m.Step(e, dt);
    if (k == 0) v[1].z() = 1.0;  // resolution manoeuvre after the first detection
    for (int d = 0; d < 2; ++d) p[d] += v[d] * dt;
  }
  EXPECT_TRUE(first_conflict);
  EXPECT_GT(min_vertical_at_pass, 5.0);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.conflicts, 1);
  EXPECT_EQ(r.loss_events, 0);
  EXPECT_EQ(r.los_pair_time_s, 0.0);
  EXPECT_DOUBLE_EQ(r.intrusion_prevention_rate, 1.0);
}

TEST(SeparationMetricsTest, GeofenceViolationsCountEntriesAndFedCounts) {
  SeparationMetrics m(2);
  const double dt = 0.2;
  const std::vector<std::vector<std::uint8_t>> flags = {{0, 0}, {1, 0}, {1, 0}, {0, 1}, {1, 1}};
  for (const auto& f : flags) m.Step({}, dt, f);
  m.AddGeofenceViolations(1, 2);
  m.AddGeofenceViolations(1, -4);  // ignored
  EXPECT_EQ(m.flight(0).geofence_violations, 2);
  EXPECT_NEAR(m.flight(0).geofence_time_s, 3 * dt, 1e-12);
  EXPECT_EQ(m.flight(1).geofence_violations, 3);
  EXPECT_NEAR(m.flight(1).geofence_time_s, 2 * dt, 1e-12);
  EXPECT_EQ(m.Summary().geofence_violations, 5);
}

TEST(SeparationMetricsTest, GoalRatePathEfficiencyAndDelay) {
  SeparationMetrics m(4);
  m.EndFlight(0, {true, 120.0, 100.0, 20.0, 16.0});
  m.EndFlight(1, {true, 100.0, 100.0, 15.0, 16.0});
  m.EndFlight(2, {false, 30.0, 100.0, 5.0, 16.0});  // crashed: excluded from the means
  // Flight 3 never ends (still airborne): not counted in the goal rate.
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.flights, 4);
  EXPECT_EQ(r.flights_ended, 3);
  EXPECT_EQ(r.goals_reached, 2);
  EXPECT_DOUBLE_EQ(r.goal_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.flight(0).path_efficiency, 1.2);
  EXPECT_DOUBLE_EQ(m.flight(0).delay_s, 4.0);
  EXPECT_DOUBLE_EQ(m.flight(2).path_efficiency, 0.3);
  EXPECT_DOUBLE_EQ(r.mean_path_efficiency, 1.1);
  EXPECT_DOUBLE_EQ(r.mean_delay_s, 1.5);
  EXPECT_DOUBLE_EQ(r.mean_nominal_time_s, 16.0);  // of the goal-reaching flights 0 and 1
  EXPECT_DOUBLE_EQ(m.flight(2).nominal_time_s, 16.0);
  EXPECT_TRUE(std::isnan(m.flight(3).delay_s));
  m.EndFlight(3, {true, 50.0, 0.0, 10.0, 10.0});  // no nominal length: efficiency undefined
  EXPECT_TRUE(std::isnan(m.flight(3).path_efficiency));
  EXPECT_DOUBLE_EQ(m.Summary().mean_path_efficiency, 1.1);
  EXPECT_DOUBLE_EQ(m.Summary().goal_rate, 0.75);
  EXPECT_DOUBLE_EQ(m.Summary().mean_nominal_time_s, 14.0);  // (16 + 16 + 10) / 3
}

TEST(SeparationMetricsTest, MultiAircraftConflictsCountSimultaneousPartners) {
  SeparationMetrics m(5);
  // Step 1: 0-1 and 0-2 in conflict at once: flight 0 has degree 2, flights 1 and 2 degree 1.
  m.Step(std::vector<PairEncounter>{Enc(0, 1, kC), Enc(0, 2, kC)}, 0.1);
  // Step 2: 3-4 in conflict, and a pair with no conflict flag (not counted).
  m.Step(std::vector<PairEncounter>{Enc(1, 2, 0), Enc(3, 4, kC)}, 0.1);
  // Step 3: 3 with one other at a time only, although over two steps it met two.
  m.Step(std::vector<PairEncounter>{Enc(2, 3, kC)}, 0.1);
  EXPECT_EQ(m.flight(0).max_conflict_degree, 2);
  EXPECT_EQ(m.flight(1).max_conflict_degree, 1);
  EXPECT_EQ(m.flight(3).max_conflict_degree, 1);
  const RunMetrics r = m.Summary();
  EXPECT_EQ(r.conflict_flights, 5);
  EXPECT_EQ(r.multi_conflict_flights, 1);
}

TEST(SeparationMetricsTest, TotalsMatchTheSummary) {
  SeparationMetrics m(3);
  m.Step(std::vector<PairEncounter>{Enc(0, 1, kL, 0.2), Enc(1, 2, kC)}, 0.5);
  const EventTotals early = m.Totals();
  m.Step(std::vector<PairEncounter>{Enc(0, 1, kX, 0.9), Enc(1, 2, kN, 0.4)}, 0.5);
  const EventTotals t = m.Totals();
  const RunMetrics r = m.Summary();
  EXPECT_EQ(early.steps, 1);
  EXPECT_EQ(early.loss_events, 1);
  EXPECT_EQ(t.steps, r.steps);
  EXPECT_EQ(t.conflicts, r.conflicts);
  EXPECT_EQ(t.loss_events, r.loss_events);
  EXPECT_EQ(t.nmac_events, r.nmac_events);
  EXPECT_EQ(t.collisions, r.collisions);
  EXPECT_DOUBLE_EQ(t.los_pair_time_s, r.los_pair_time_s);
  EXPECT_EQ(t.loss_events, 2);
  EXPECT_DOUBLE_EQ(t.los_pair_time_s, 1.5);
}

}  // namespace
}  // namespace utm
