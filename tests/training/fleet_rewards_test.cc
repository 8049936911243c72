#include "training/fleet_rewards.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/utm/fleet_worlds.h"

namespace utm::training {
namespace {

using testing::addCruiser;
using testing::emptyFleet;

// Runs `steps` forward-level steps of every drone and returns drone 0's rewards.
std::vector<float> rewardsOfFirst(const Fleet& f, int steps, FleetRewards w = {}) {
  FleetSim sim(f, 1);
  FleetRewardTracker tracker(f, w);
  std::vector<int> actions(f.size(), 1);
  std::vector<float> r(f.size());
  std::vector<float> out;
  sim.sense();
  for (int t = 0; t < steps && !sim.done(); ++t) {
    if (!sim.state().flying(0)) break;
    tracker.before(sim);
    sim.advance(actions);
    sim.sense();
    tracker.after(sim, r);
    out.push_back(r[0]);
  }
  return out;
}

TEST(FleetRewardsTest, ProgressAlongTheRouteMinusTheStepPenalty) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  const std::vector<float> r = rewardsOfFirst(f, 5);
  ASSERT_EQ(r.size(), 5u);
  for (const float v : r) EXPECT_NEAR(v, 0.1 * 0.75 - 0.01, 1e-5);
}

TEST(FleetRewardsTest, LossOfSeparationCostsBySeverityAndNmacOnTop) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  addCruiser(f, "them", FlightKind::kNonCooperative, Vec3(30, 0, 20), Vec3(-150, 0, 20));
  const std::vector<float> r = rewardsOfFirst(f, 40);
  const float clear = 0.1f * 0.75f - 0.01f;
  // 30 m apart closing at 15 m/s: LoS after about (30 - 10) / 1.5 = 13 steps, NMAC after 17.
  ASSERT_GE(r.size(), 18u);
  EXPECT_NEAR(r[5], clear, 1e-5);
  EXPECT_LT(r[14], clear - 0.5 * 0.5);  // LoS penalty at severity > 0
  EXPECT_LT(r[17], r[14] - 0.9);        // NMAC adds 1 per step, severity grows
  // The run ends with the head-on collision: the last reward carries the crash penalty.
  EXPECT_LT(r.back(), -20.0f);
}

TEST(FleetRewardsTest, LandingPaysTheGoalAndTheRestOfTheRoute) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(3, 0, 20));
  const std::vector<float> r = rewardsOfFirst(f, 20);
  ASSERT_FALSE(r.empty());
  EXPECT_GT(r.back(), 10.0f - 0.01f);
}

TEST(FleetRewardsTest, PartnerIsNotALossOfSeparation) {
  Fleet f = emptyFleet();
  addCruiser(f, "lead", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  addCruiser(f, "friend", FlightKind::kCooperative, Vec3(0, 3, 20), Vec3(150, 3, 20));
  f.partner[0] = 1;
  f.partner[1] = 0;
  for (const float v : rewardsOfFirst(f, 5)) EXPECT_NEAR(v, 0.1 * 0.75 - 0.01, 1e-5);
}

TEST(FleetRewardsTest, RejectsOutOfRangeConstants) {
  FleetRewards w;
  w.collision = 1.0;
  EXPECT_THROW(w.validate(), std::invalid_argument);
  w = {};
  w.drift_tolerance_m = 0.0;
  EXPECT_THROW(w.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace utm::training
