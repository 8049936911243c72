// The six discrete actions of the paper and their exact displacement vectors.
//
// Every action moves a drone by exactly `delta` metres (0.75 m by default). Actions are relative
// to the drone's *reference direction* r (Hero/Friend: toward the next waypoint of the nominal
// route; Adversary: toward the Hero). From r we build a frame:
//   f  horizontal forward unit vector = r's horizontal part, normalised; when r is (nearly)
//      vertical or zero (|r_xy| < 1e-9 m) the drone's current heading is used instead;
//   l  left = z x f;            z = (0, 0, 1);
//   e  elevation of r in [-pi/2, pi/2] (0 when r is zero).
// Displacements (delta = move distance):
//   0 forward-climb    delta * (cos b f + sin b z),  b = max(45 deg, e)
//   1 forward-level    delta * f
//   2 forward-descend  delta * (cos b f + sin b z),  b = min(-45 deg, e)
//   3 strafe-left      delta * l
//   4 strafe-right    -delta * l
//   5 backward        -delta * f
// So on cruise legs (e = 0) climb/descend are 45 deg diagonals, while on the vertical takeoff
// (e = +90 deg) forward-climb is straight up and on the landing leg (e = -90 deg)
// forward-descend is straight down; on a steep leg they follow the leg exactly.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "utm/geometry.h"

namespace utm {

/// Discrete action index, 0..5 (the policy's output order).
enum class Action : std::uint8_t {
  kForwardClimb = 0,
  kForwardLevel = 1,
  kForwardDescend = 2,
  kStrafeLeft = 3,
  kStrafeRight = 4,
  kBackward = 5,
};

/// Number of discrete actions.
inline constexpr int kNumActions = 6;

/// Short name of an action ("forward-climb", ...).
std::string_view actionName(Action a);

/// Local frame of one drone for one step (see the file comment).
struct ActionFrame {
  Vec3 forward = Vec3::UnitX();  ///< horizontal unit vector f
  Vec3 left = Vec3::UnitY();     ///< horizontal unit vector l = z x f
  double elevation = 0.0;        ///< elevation of the reference direction [rad], [-pi/2, pi/2]
};

/// Builds the frame from the reference direction `ref` (any length, may be zero) and the
/// drone's current horizontal heading `heading` (unit, z = 0), used when `ref` is vertical.
ActionFrame makeActionFrame(const Vec3& ref, const Vec3& heading);

/// Displacement [m] of action `a` in `frame` for a move distance `delta` > 0; its norm is delta.
Vec3 actionDisplacement(Action a, const ActionFrame& frame, double delta);

/// All six displacements at once, indexed by action.
std::array<Vec3, kNumActions> actionDisplacements(const ActionFrame& frame, double delta);

}  // namespace utm
