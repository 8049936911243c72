#include "utm/encounter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "utm/rng.h"

namespace utm {
namespace {

constexpr double kR = 1.5;       // collision radius [m]
constexpr double kCap = 10.0;    // TTC cap [s]
constexpr double kRange = 10.0;  // risk range [m]
constexpr double kTol = 1e-12;

Encounter eval(const Vec3& r, const Vec3& v) { return evaluateEncounter(r, v, kR, kCap, kRange); }

TEST(EncounterTest, HeadOn) {
  // Intruder 10 m ahead closing at 2 m/s: |10 - 2t| = 1.5 -> t = 4.25 s; CPA at t = 20/4 = 5 s,
  // distance 0; risk = (1 - 0/10) * (1 - 5/10) = 0.5.
  const Encounter e = eval(Vec3(10, 0, 0), Vec3(-2, 0, 0));
  EXPECT_NEAR(e.distance, 10.0, kTol);
  EXPECT_NEAR(e.ttc, 4.25, kTol);
  EXPECT_NEAR(e.t_cpa, 5.0, kTol);
  EXPECT_NEAR(e.d_cpa, 0.0, kTol);
  EXPECT_NEAR(e.closing_speed, 2.0, kTol);
  EXPECT_NEAR(e.risk, 0.5, kTol);
}

TEST(EncounterTest, VerticalHeadOn) {
  // From above, 6 m, closing at 3 m/s: TTC = 4.5/3 = 1.5 s, CPA at 2 s; risk = 1 * 0.8.
  const Encounter e = eval(Vec3(0, 0, 6), Vec3(0, 0, -3));
  EXPECT_NEAR(e.ttc, 1.5, kTol);
  EXPECT_NEAR(e.t_cpa, 2.0, kTol);
  EXPECT_NEAR(e.risk, 0.8, kTol);
}

TEST(EncounterTest, OffsetHitAndNearMiss) {
  // Lateral offset 1 m < radius: (10 - 2t)^2 + 1 = 2.25 -> t = (10 - sqrt(1.25)) / 2.
  Encounter e = eval(Vec3(10, 1, 0), Vec3(-2, 0, 0));
  EXPECT_NEAR(e.ttc, (10.0 - std::sqrt(1.25)) / 2.0, kTol);
  EXPECT_NEAR(e.t_cpa, 5.0, kTol);
  EXPECT_NEAR(e.d_cpa, 1.0, kTol);
  EXPECT_NEAR(e.risk, 0.9 * 0.5, kTol);
  // Offset 3 m > radius: never within 1.5 m -> TTC = cap; d_cpa = 3, risk = 0.7 * 0.5.
  e = eval(Vec3(10, 3, 0), Vec3(-2, 0, 0));
  EXPECT_EQ(e.ttc, kCap);
  EXPECT_NEAR(e.t_cpa, 5.0, kTol);
  EXPECT_NEAR(e.d_cpa, 3.0, kTol);
  EXPECT_NEAR(e.risk, 0.35, kTol);
}

TEST(EncounterTest, DivergingGivesCap) {
  const Encounter e = eval(Vec3(10, 0, 0), Vec3(2, 0, 0));
  EXPECT_EQ(e.ttc, kCap);
  EXPECT_EQ(e.t_cpa, 0.0);
  EXPECT_NEAR(e.d_cpa, 10.0, kTol);
  EXPECT_NEAR(e.closing_speed, -2.0, kTol);
  EXPECT_NEAR(e.risk, 0.0, kTol);  // max(0, 1 - 10/10) * 1
}

TEST(EncounterTest, AlreadyInsideGivesZero) {
  Encounter e = eval(Vec3(1, 0, 0), Vec3(5, 0, 0));  // inside and leaving
  EXPECT_EQ(e.ttc, 0.0);
  e = eval(Vec3(0, 1.2, 0), Vec3::Zero());  // inside, at rest
  EXPECT_EQ(e.ttc, 0.0);
  EXPECT_NEAR(e.risk, 1.0 - 0.12, kTol);  // d_cpa = 1.2, t_cpa = 0
  e = eval(Vec3::Zero(), Vec3::Zero());   // same point
  EXPECT_EQ(e.ttc, 0.0);
  EXPECT_EQ(e.distance, 0.0);
  EXPECT_EQ(e.closing_speed, 0.0);
  EXPECT_NEAR(e.risk, 1.0, kTol);
}

TEST(EncounterTest, ParallelEqualVelocityGivesCap) {
  // Relative velocity 0: TTC = cap, CPA now; risk = 1 - |(5,5,0)|/10.
  const Encounter e = eval(Vec3(5, 5, 0), Vec3::Zero());
  EXPECT_EQ(e.ttc, kCap);
  EXPECT_EQ(e.t_cpa, 0.0);
  EXPECT_NEAR(e.d_cpa, std::sqrt(50.0), kTol);
  EXPECT_EQ(e.closing_speed, 0.0);
  EXPECT_NEAR(e.risk, 1.0 - std::sqrt(50.0) / 10.0, kTol);
  // Below 1e-9 m/s relative speed also counts as no motion.
  EXPECT_EQ(eval(Vec3(5, 0, 0), Vec3(-1e-10, 0, 0)).ttc, kCap);
}

TEST(EncounterTest, FarEncountersAreCapped) {
  // TTC 49.25 s > cap; t_cpa 50 s -> clamped to 10 s, d_cpa = 100 - 20 = 80 m, risk 0.
  const Encounter e = eval(Vec3(100, 0, 0), Vec3(-2, 0, 0));
  EXPECT_EQ(e.ttc, kCap);
  EXPECT_EQ(e.t_cpa, kCap);
  EXPECT_NEAR(e.d_cpa, 80.0, kTol);
  EXPECT_EQ(e.risk, 0.0);
}

TEST(EncounterTest, ImminentArrivalHasRiskNearOne) {
  // 1.6 m away closing at 100 m/s: TTC 1 ms, CPA at 16 ms; risk = 1 - 0.016/10.
  const Encounter e = eval(Vec3(1.6, 0, 0), Vec3(-100, 0, 0));
  EXPECT_NEAR(e.ttc, 0.001, 1e-12);
  EXPECT_NEAR(e.risk, 1.0 - 0.0016, 1e-12);
}

TEST(EncounterTest, ParametersAreHonoured) {
  // Radius 3 m: |10 - 2t| = 3 -> 3.5 s. Cap 2 s: CPA clamped to 2 s, d = 6, risk range 20:
  // (1 - 6/20) * (1 - 2/2) = 0.
  Encounter e = evaluateEncounter(Vec3(10, 0, 0), Vec3(-2, 0, 0), 3.0, 10.0, 20.0);
  EXPECT_NEAR(e.ttc, 3.5, kTol);
  EXPECT_NEAR(e.risk, 1.0 * 0.5, kTol);
  e = evaluateEncounter(Vec3(10, 0, 0), Vec3(-2, 0, 0), 1.5, 2.0, 20.0);
  EXPECT_EQ(e.ttc, 2.0);
  EXPECT_EQ(e.t_cpa, 2.0);
  EXPECT_NEAR(e.d_cpa, 6.0, kTol);
  EXPECT_NEAR(e.risk, 0.0, kTol);
}

TEST(EncounterTest, RangesHoldOnRandomEncounters) {
  Rng rng(7);
  for (int k = 0; k < 20000; ++k) {
    const Vec3 r(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-10, 10));
    const Vec3 v(rng.uniform(-15, 15), rng.uniform(-15, 15), rng.uniform(-5, 5));
    const Encounter e = eval(r, v);
    ASSERT_GE(e.ttc, 0.0);
    ASSERT_LE(e.ttc, kCap);
    ASSERT_GE(e.t_cpa, 0.0);
    ASSERT_LE(e.t_cpa, kCap);
    ASSERT_GE(e.risk, 0.0);
    ASSERT_LE(e.risk, 1.0);
    ASSERT_LE(e.d_cpa, e.distance + 1e-9);
    // A finite TTC is the first time the distance equals the radius.
    if (e.ttc > 0.0 && e.ttc < kCap) {
      ASSERT_NEAR((r + v * e.ttc).norm(), kR, 1e-6);
      ASSERT_LE(e.d_cpa, kR + 1e-9);
    }
  }
}

}  // namespace
}  // namespace utm
