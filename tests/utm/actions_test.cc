#include "utm/actions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace utm {
namespace {

constexpr double kDelta = 0.75;
constexpr double kTol = 1e-12;
constexpr double kInvSqrt2 = 1.0 / std::numbers::sqrt2;
// 0.75 * cos(45 deg) = 0.75 / sqrt(2).
constexpr double kD45 = 0.53033008588991064;
const Vec3 kDiagonal(kInvSqrt2, kInvSqrt2, 0.0);

void expectVec(const Vec3& got, const Vec3& want, const std::string& what) {
  EXPECT_NEAR(got.x(), want.x(), kTol) << what;
  EXPECT_NEAR(got.y(), want.y(), kTol) << what;
  EXPECT_NEAR(got.z(), want.z(), kTol) << what;
}

std::array<Vec3, kNumActions> moves(const Vec3& ref, const Vec3& heading) {
  return actionDisplacements(makeActionFrame(ref, heading), kDelta);
}

TEST(ActionsTest, NamesAndIndicesFollowThePolicyOutputOrder) {
  EXPECT_EQ(kNumActions, 6);
  EXPECT_EQ(static_cast<int>(Action::kForwardClimb), 0);
  EXPECT_EQ(static_cast<int>(Action::kForwardLevel), 1);
  EXPECT_EQ(static_cast<int>(Action::kForwardDescend), 2);
  EXPECT_EQ(static_cast<int>(Action::kStrafeLeft), 3);
  EXPECT_EQ(static_cast<int>(Action::kStrafeRight), 4);
  EXPECT_EQ(static_cast<int>(Action::kBackward), 5);
  EXPECT_EQ(actionName(Action::kForwardClimb), "forward-climb");
  EXPECT_EQ(actionName(Action::kForwardLevel), "forward-level");
  EXPECT_EQ(actionName(Action::kForwardDescend), "forward-descend");
  EXPECT_EQ(actionName(Action::kStrafeLeft), "strafe-left");
  EXPECT_EQ(actionName(Action::kStrafeRight), "strafe-right");
  EXPECT_EQ(actionName(Action::kBackward), "backward");
}

TEST(ActionsTest, FrameAlongPlusX) {
  const ActionFrame f = makeActionFrame(Vec3(5, 0, 0), Vec3::UnitY());
  expectVec(f.forward, Vec3(1, 0, 0), "forward");
  expectVec(f.left, Vec3(0, 1, 0), "left = z x f");
  EXPECT_DOUBLE_EQ(f.elevation, 0.0);
}

TEST(ActionsTest, CruiseFrameAlongPlusX) {
  // e = 0: climb and descend are the 45 degree diagonals.
  const auto m = moves(Vec3(5, 0, 0), Vec3::UnitY());
  expectVec(m[0], Vec3(kD45, 0, kD45), "forward-climb");
  expectVec(m[1], Vec3(0.75, 0, 0), "forward-level");
  expectVec(m[2], Vec3(kD45, 0, -kD45), "forward-descend");
  expectVec(m[3], Vec3(0, 0.75, 0), "strafe-left");
  expectVec(m[4], Vec3(0, -0.75, 0), "strafe-right");
  expectVec(m[5], Vec3(-0.75, 0, 0), "backward");
}

TEST(ActionsTest, CruiseFrameAlongTheTemplateDiagonal) {
  // Reference (20.3, 20.3, 0): f = (1, 1, 0)/sqrt2, l = (-1, 1, 0)/sqrt2.
  // Climb: 0.75 * (cos45 * f + sin45 * z) = (0.375, 0.375, 0.75/sqrt2).
  const auto m = moves(Vec3(20.3, 20.3, 0), Vec3::UnitX());
  expectVec(m[0], Vec3(0.375, 0.375, kD45), "forward-climb");
  expectVec(m[1], Vec3(kD45, kD45, 0), "forward-level");
  expectVec(m[2], Vec3(0.375, 0.375, -kD45), "forward-descend");
  expectVec(m[3], Vec3(-kD45, kD45, 0), "strafe-left");
  expectVec(m[4], Vec3(kD45, -kD45, 0), "strafe-right");
  expectVec(m[5], Vec3(-kD45, -kD45, 0), "backward");
}

TEST(ActionsTest, ReferenceLengthDoesNotMatter) {
  const auto a = moves(Vec3(0.01, 0.02, 0.005), Vec3::UnitX());
  const auto b = moves(Vec3(100, 200, 50), Vec3::UnitX());
  for (int k = 0; k < kNumActions; ++k) expectVec(a[k], b[k], "action " + std::to_string(k));
}

TEST(ActionsTest, VerticalTakeoffLegClimbsStraightUpAndFliesLevelAlongTheHeading) {
  // Reference straight up (takeoff leg): f = heading, e = +90 deg.
  const ActionFrame f = makeActionFrame(Vec3(0, 0, 10.5), kDiagonal);
  expectVec(f.forward, kDiagonal, "forward = heading");
  EXPECT_NEAR(f.elevation, std::numbers::pi / 2, kTol);
  const auto m = actionDisplacements(f, kDelta);
  expectVec(m[0], Vec3(0, 0, 0.75), "forward-climb is straight up");
  expectVec(m[1], Vec3(kD45, kD45, 0), "forward-level along the heading");
  // b = min(-45 deg, +90 deg) = -45 deg.
  expectVec(m[2], Vec3(0.375, 0.375, -kD45), "forward-descend");
  expectVec(m[3], Vec3(-kD45, kD45, 0), "strafe-left");
  expectVec(m[4], Vec3(kD45, -kD45, 0), "strafe-right");
  expectVec(m[5], Vec3(-kD45, -kD45, 0), "backward");
}

TEST(ActionsTest, VerticalLandingLegDescendsStraightDown) {
  const ActionFrame f = makeActionFrame(Vec3(0, 0, -10.5), Vec3::UnitX());
  EXPECT_NEAR(f.elevation, -std::numbers::pi / 2, kTol);
  const auto m = actionDisplacements(f, kDelta);
  expectVec(m[2], Vec3(0, 0, -0.75), "forward-descend is straight down");
  // b = max(45 deg, -90 deg) = 45 deg.
  expectVec(m[0], Vec3(kD45, 0, kD45), "forward-climb");
  expectVec(m[1], Vec3(0.75, 0, 0), "forward-level along the heading");
  expectVec(m[3], Vec3(0, 0.75, 0), "strafe-left");
  expectVec(m[5], Vec3(-0.75, 0, 0), "backward");
}

TEST(ActionsTest, SteepClimbingLegIsFollowedExactly) {
  // Reference (3, 0, 4): elevation atan2(4, 3) = 53.13 deg > 45, cos = 0.6, sin = 0.8.
  const ActionFrame f = makeActionFrame(Vec3(3, 0, 4), Vec3::UnitY());
  EXPECT_NEAR(f.elevation, std::atan2(4.0, 3.0), kTol);
  const auto m = actionDisplacements(f, kDelta);
  expectVec(m[0], Vec3(0.45, 0, 0.6), "forward-climb follows the leg");
  expectVec(m[2], Vec3(kD45, 0, -kD45), "forward-descend stays at -45 deg");
}

TEST(ActionsTest, SteepDescendingLegIsFollowedExactly) {
  // Reference (0, -3, -4): f = -y, l = z x f = +x, elevation -53.13 deg.
  const auto m = moves(Vec3(0, -3, -4), Vec3::UnitX());
  expectVec(m[2], Vec3(0, -0.45, -0.6), "forward-descend follows the leg");
  expectVec(m[0], Vec3(0, -kD45, kD45), "forward-climb stays at +45 deg");
  expectVec(m[1], Vec3(0, -0.75, 0), "forward-level");
  expectVec(m[3], Vec3(0.75, 0, 0), "strafe-left (facing south, left is east)");
  expectVec(m[4], Vec3(-0.75, 0, 0), "strafe-right");
  expectVec(m[5], Vec3(0, 0.75, 0), "backward");
}

TEST(ActionsTest, ShallowLegKeepsTheDiagonals) {
  // Elevation atan2(1, 4) = 14 deg: climb = +45 deg, descend = -45 deg.
  const auto m = moves(Vec3(4, 0, 1), Vec3::UnitY());
  expectVec(m[0], Vec3(kD45, 0, kD45), "forward-climb");
  expectVec(m[2], Vec3(kD45, 0, -kD45), "forward-descend");
  expectVec(m[1], Vec3(0.75, 0, 0), "forward-level is horizontal");
}

TEST(ActionsTest, ZeroReferenceUsesTheHeading) {
  const ActionFrame f = makeActionFrame(Vec3::Zero(), Vec3::UnitY());
  expectVec(f.forward, Vec3(0, 1, 0), "forward = heading");
  expectVec(f.left, Vec3(-1, 0, 0), "left");
  EXPECT_EQ(f.elevation, 0.0);
  const auto m = actionDisplacements(f, kDelta);
  expectVec(m[0], Vec3(0, kD45, kD45), "forward-climb");
  expectVec(m[1], Vec3(0, 0.75, 0), "forward-level");
  expectVec(m[2], Vec3(0, kD45, -kD45), "forward-descend");
  expectVec(m[3], Vec3(-0.75, 0, 0), "strafe-left");
  expectVec(m[4], Vec3(0.75, 0, 0), "strafe-right");
  expectVec(m[5], Vec3(0, -0.75, 0), "backward");
}

TEST(ActionsTest, NearlyVerticalReferenceBelowThresholdUsesTheHeading) {
  // |r_xy| = 1e-12 < 1e-9 m: the tiny +x part is ignored, the heading (-x) is used.
  const ActionFrame f = makeActionFrame(Vec3(1e-12, 0, 5), -Vec3::UnitX());
  expectVec(f.forward, Vec3(-1, 0, 0), "forward = heading");
  EXPECT_NEAR(f.elevation, std::numbers::pi / 2, 1e-9);
  // Just above the threshold the reference wins.
  const ActionFrame g = makeActionFrame(Vec3(1e-6, 0, 5), -Vec3::UnitX());
  expectVec(g.forward, Vec3(1, 0, 0), "forward = reference");
}

TEST(ActionsTest, EveryDisplacementHasNormDelta) {
  const Vec3 refs[] = {Vec3(1, 0, 0),     Vec3(-3, 2, 0),    Vec3(0, 0, 1),    Vec3(0, 0, -7),
                       Vec3(1, 1, 1),     Vec3(2, -1, -5),   Vec3(0.3, 0, 20), Vec3(0, 0, 0),
                       Vec3(-1, -1, 0.5), Vec3(1e-12, 0, -1)};
  const Vec3 headings[] = {Vec3::UnitX(), Vec3::UnitY(), kDiagonal, Vec3(-0.6, 0.8, 0)};
  for (double delta : {0.75, 0.1, 2.0}) {
    for (const Vec3& r : refs) {
      for (const Vec3& h : headings) {
        const ActionFrame f = makeActionFrame(r, h);
        EXPECT_NEAR(f.forward.norm(), 1.0, kTol);
        EXPECT_EQ(f.forward.z(), 0.0);
        EXPECT_NEAR(f.left.dot(f.forward), 0.0, kTol);
        for (int a = 0; a < kNumActions; ++a) {
          const Vec3 d = actionDisplacement(static_cast<Action>(a), f, delta);
          EXPECT_NEAR(d.norm(), delta, 1e-12) << "action " << a << " ref " << r.transpose();
        }
      }
    }
  }
}

TEST(ActionsTest, ArrayMatchesSingleDisplacements) {
  const ActionFrame f = makeActionFrame(Vec3(2, -1, 3), kDiagonal);
  const auto all = actionDisplacements(f, 1.25);
  for (int a = 0; a < kNumActions; ++a) {
    EXPECT_EQ(all[a], actionDisplacement(static_cast<Action>(a), f, 1.25));
  }
}

}  // namespace
}  // namespace utm
