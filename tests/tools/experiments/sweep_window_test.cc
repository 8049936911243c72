#include "tools/experiments/sweep_window.h"

#include <gtest/gtest.h>

#include <string>

#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"

namespace utm::experiments {
namespace {

// A small regression corridor flown without avoidance, recorded state by state.
struct RecordedRun {
  SteadyStateRecorder recorder;
  policy::FleetRunResult result;
  double dt_s = 0.0;  // the fleet's step length [s]
};

RecordedRun flyCorridor(int flights) {
  const std::string file =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_07_f16.corridor.pbtxt";
  const scenario::CorridorScenario corridor = scenario::loadCorridor(file);
  scenario::CorridorOptions co;
  co.flights = flights;
  const Fleet fleet = scenario::buildCorridorFleet(corridor, corridor.seed(), co, file);
  RecordedRun run;
  run.dt_s = fleet.world.sim.dt;
  run.result = policy::runFleet(
      fleet, policy::AvoidanceMode::kNone, nullptr, 1,
      [&](const FleetSim& sim, const policy::FleetController&) { run.recorder.record(sim); });
  return run;
}

TEST(SweepWindowTest, WindowCountsAreWithinTheWholeRun) {
  const RecordedRun run = flyCorridor(16);
  const RunMetrics& m = run.result.metrics;
  ASSERT_GT(m.conflicts, 0);
  const SteadyWindowMetrics w = run.recorder.window(0.9);
  ASSERT_GE(w.first_step, 0);
  EXPECT_LE(w.first_step, w.last_step);
  EXPECT_LT(w.last_step, run.result.steps);
  EXPECT_GT(w.flight_hours, 0.0);
  EXPECT_LT(w.flight_hours, run.recorder.flightHours());
  EXPECT_LE(w.conflicts, m.conflicts);
  EXPECT_LE(w.loss_events, m.loss_events);
  EXPECT_LE(w.nmac_events, m.nmac_events);
  EXPECT_LE(w.collisions, m.collisions);
  EXPECT_LE(w.los_pair_time_s, m.los_pair_time_s + 1e-9);
  EXPECT_LE(w.flights_ended, m.flights_ended);
  EXPECT_LE(w.goals_reached, w.flights_ended);
  // Window time is its number of states x dt.
  EXPECT_NEAR(w.time_s, (w.last_step - w.first_step + 1) * run.dt_s, 1e-9);
}

TEST(SweepWindowTest, ALowLevelCoversEveryAirborneState) {
  const RecordedRun run = flyCorridor(16);
  const SteadyWindowMetrics all = run.recorder.window(1e-9);
  // Every drone-second airborne is inside the window, and so is every event but those of the
  // final state (never decided in, so not recorded).
  EXPECT_NEAR(all.flight_hours, run.recorder.flightHours(), 1e-12);
  EXPECT_LE(all.conflicts, run.result.metrics.conflicts);
  EXPECT_GE(all.conflicts, run.result.metrics.conflicts - 1);
  const SteadyWindowMetrics peak = run.recorder.window(1.0);
  EXPECT_GE(peak.first_step, all.first_step);
  EXPECT_LE(peak.last_step, all.last_step);
  EXPECT_LE(peak.conflicts, all.conflicts);
  // Whole-run flight hours: at least the peak count for one step.
  EXPECT_GE(run.recorder.flightHours(), run.result.peak_airborne * run.dt_s / 3600.0);
}

TEST(SweepWindowTest, NoWindowWithoutTraffic) {
  const SteadyWindowMetrics w = SteadyStateRecorder{}.window(0.9);
  EXPECT_EQ(w.first_step, -1);
  EXPECT_EQ(w.conflicts, 0);
  EXPECT_EQ(w.flight_hours, 0.0);
  EXPECT_EQ(SteadyStateRecorder{}.flightHours(), 0.0);
}

}  // namespace
}  // namespace utm::experiments
