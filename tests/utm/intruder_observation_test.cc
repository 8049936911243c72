#include "utm/intruder_observation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "tests/utm/fleet_worlds.h"
#include "utm/fleet_step.h"

namespace utm {
namespace {

using testing::addCruiser;
using testing::emptyFleet;

struct Observed {
  std::vector<float> obs;
  std::vector<float> mask;
  std::vector<std::int32_t> ranked;
};

// Flies every drone one forward-level step (so velocities are set), then observes `self`.
Observed observe(const Fleet& f, int self, const IntruderObservationParams& p = {}) {
  FleetSim sim(f, 1);
  sim.sense();
  std::vector<int> actions(f.size(), 1);
  sim.advance(actions);
  sim.sense();
  SpatialGrid grid;
  grid.Build(sim.state().pos, sim.activeMask(), p.sensing_range_m);
  std::vector<std::uint8_t> coop(f.size());
  for (int i = 0; i < f.size(); ++i) coop[i] = f.kind[i] == FlightKind::kCooperative;
  Observed o;
  o.obs.assign(p.dim(), -7.0f);
  o.mask.assign(p.max_intruders, -7.0f);
  IntruderScratch scratch;
  buildIntruderObservation(f.world, sim.state(), grid, coop, self, f.partner[self], p, o.obs,
                           o.mask, scratch);
  o.ranked = scratch.ranked;
  return o;
}

float slot(const Observed& o, int k, int feature) {
  return o.obs[kFleetOwnDim + k * kFleetIntruderDim + feature];
}

TEST(IntruderObservationTest, HeadOnIntruderIsAheadWithItsTimeToLoss) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  addCruiser(f, "them", FlightKind::kNonCooperative, Vec3(40, 0, 20), Vec3(-150, 0, 20));
  const Observed o = observe(f, 0);
  ASSERT_EQ(o.ranked, std::vector<std::int32_t>({1}));
  EXPECT_EQ(o.mask[0], 1.0f);
  for (int k = 1; k < 8; ++k) EXPECT_EQ(o.mask[k], 0.0f);
  // One 0.75 m step each: 38.5 m apart, closing at 15 m/s.
  EXPECT_NEAR(slot(o, 0, kFiRelF), 38.5, 1e-4);
  EXPECT_NEAR(slot(o, 0, kFiRelL), 0.0, 1e-4);
  EXPECT_NEAR(slot(o, 0, kFiRelVelF), -15.0, 1e-3);
  EXPECT_NEAR(slot(o, 0, kFiBearingCos), 1.0, 1e-6);
  EXPECT_NEAR(slot(o, 0, kFiProtectedMargin), 28.5, 1e-4);
  EXPECT_NEAR(slot(o, 0, kFiNmacMargin), 34.5, 1e-4);
  EXPECT_NEAR(slot(o, 0, kFiTimeToLoss), 28.5 / 15.0, 1e-3);
  EXPECT_NEAR(slot(o, 0, kFiTcpa), 38.5 / 15.0, 1e-3);
  EXPECT_NEAR(slot(o, 0, kFiDcpaHorizontal), 0.0, 1e-3);
  EXPECT_EQ(slot(o, 0, kFiLoss), 0.0f);
  EXPECT_EQ(slot(o, 0, kFiCooperative), 0.0f);
  EXPECT_EQ(o.obs[kFoNeighbours], 1.0f);
  EXPECT_NEAR(o.obs[kFoVelF], 7.5, 1e-4);
  // Padded slots are zero.
  for (int i = int{kFleetOwnDim} + kFleetIntruderDim; i < static_cast<int>(o.obs.size()); ++i) {
    EXPECT_EQ(o.obs[i], 0.0f) << i;
  }
}

TEST(IntruderObservationTest, RanksByTimeToLossNotDistance) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  // Near but flying alongside, 12 m to the left: never in LoS.
  addCruiser(f, "alongside", FlightKind::kCooperative, Vec3(0, 12, 20), Vec3(150, 12, 20));
  // Farther, head-on: LoS in about 2 s.
  addCruiser(f, "head-on", FlightKind::kNonCooperative, Vec3(40, 0, 20), Vec3(-150, 0, 20));
  // Far, crossing from the right, LoS later.
  addCruiser(f, "crossing", FlightKind::kNonCooperative, Vec3(30, -30, 20), Vec3(30, 150, 20));
  const Observed o = observe(f, 0);
  ASSERT_EQ(o.ranked, std::vector<std::int32_t>({2, 3, 1}));
  EXPECT_EQ(slot(o, 2, kFiTimeToLoss), 20.0f);  // no LoS predicted: the horizon
  EXPECT_EQ(slot(o, 2, kFiCooperative), 1.0f);
  EXPECT_GT(slot(o, 2, kFiBearingSin), 0.99f);  // to the left
  EXPECT_LT(slot(o, 1, kFiBearingSin), 0.0f);   // to the right
  EXPECT_LT(slot(o, 0, kFiTimeToLoss), slot(o, 1, kFiTimeToLoss));
}

TEST(IntruderObservationTest, PartnerHasItsOwnBlockAndNoSlot) {
  Fleet f = emptyFleet();
  addCruiser(f, "lead", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  addCruiser(f, "friend", FlightKind::kCooperative, Vec3(0, 3, 20), Vec3(150, 3, 20));
  f.partner[0] = 1;
  f.partner[1] = 0;
  const Observed o = observe(f, 0);
  EXPECT_TRUE(o.ranked.empty());
  EXPECT_EQ(o.mask[0], 0.0f);
  EXPECT_EQ(o.obs[kFoPartnerPresent], 1.0f);
  EXPECT_NEAR(o.obs[kFoPartnerRelL], 3.0, 1e-4);
  EXPECT_EQ(o.obs[kFoNeighbours], 0.0f);
}

TEST(IntruderObservationTest, KeepsTheKMostThreateningAndCountsTheRest) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  for (int k = 0; k < 6; ++k) {  // head-on at 15, 20, ..., 40 m
    addCruiser(f, "i" + std::to_string(k), FlightKind::kNonCooperative,
               Vec3(40 - 5 * k, 0, 20 + 0.1 * k), Vec3(-150, 0, 20 + 0.1 * k));
  }
  IntruderObservationParams p;
  p.max_intruders = 3;
  const Observed o = observe(f, 0, p);
  ASSERT_EQ(static_cast<int>(o.obs.size()), kFleetOwnDim + 3 * kFleetIntruderDim);
  EXPECT_EQ(o.ranked, std::vector<std::int32_t>({6, 5, 4}));  // the nearest head-on first
  EXPECT_EQ(o.obs[kFoNeighbours], 6.0f);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(o.mask[k], 1.0f);
}

TEST(IntruderObservationTest, TheMaskFollowsFromTheFeatures) {
  Fleet f = emptyFleet();
  addCruiser(f, "me", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(150, 0, 20));
  addCruiser(f, "them", FlightKind::kNonCooperative, Vec3(20, 5, 20), Vec3(-150, 5, 20));
  addCruiser(f, "other", FlightKind::kNonCooperative, Vec3(-20, 5, 22), Vec3(-150, 5, 22));
  const Observed o = observe(f, 0);
  std::vector<float> mask(8, -1.0f);
  intruderMaskOf(o.obs, mask);
  EXPECT_EQ(mask, o.mask);
  EXPECT_EQ(mask[1], 1.0f);
  EXPECT_EQ(mask[2], 0.0f);
}

TEST(IntruderObservationTest, SameVectorWhenTheEncounterIsRotatedAndMoved) {
  auto build = [](double angle, const Vec3& shift) {
    const Eigen::AngleAxisd rot(angle, Vec3::UnitZ());
    auto at = [&](double x, double y, double z) { return Vec3(rot * Vec3(x, y, z) + shift); };
    Fleet f = emptyFleet(Aabb{Vec3(-400, -400, 0), Vec3(400, 400, 60)});
    addCruiser(f, "me", FlightKind::kCooperative, at(0, 0, 20), at(150, 0, 20));
    addCruiser(f, "a", FlightKind::kNonCooperative, at(30, 10, 22), at(-150, 30, 22));
    addCruiser(f, "b", FlightKind::kCooperative, at(20, -20, 18), at(40, 150, 18));
    return observe(f, 0);
  };
  const Observed a = build(0.0, Vec3::Zero());
  const Observed b = build(2.1, Vec3(37, -55, 0));
  ASSERT_EQ(a.ranked, b.ranked);
  for (int i = 0; i < static_cast<int>(a.obs.size()); ++i) {
    if (i >= kFoClForward && i <= kFoClDown) continue;  // the airspace walls do not rotate
    EXPECT_NEAR(a.obs[i], b.obs[i], 2e-4) << i;
  }
}

TEST(IntruderObservationTest, SchemaMatchesTheLayout) {
  const Fleet f = emptyFleet();
  IntruderObservationParams p;
  p.max_intruders = 4;
  const std::vector<Feature> s = intruderFeatureSchema(f.world, p);
  ASSERT_EQ(static_cast<int>(s.size()), p.dim());
  EXPECT_EQ(s[kFoNeighbours].name, "neighbours");
  EXPECT_EQ(s[kFleetOwnDim + 2 * kFleetIntruderDim + int{kFiTimeToLoss}].name, "i2_time_to_loss");
  p.max_intruders = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace utm
