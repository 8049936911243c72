#include "utm/actions.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace utm {

namespace {
constexpr double kMinHorizontal = 1e-9;  // [m] below this r is treated as vertical
constexpr double kDiagonal = std::numbers::pi / 4.0;
}  // namespace

std::string_view actionName(Action a) {
  switch (a) {
    case Action::kForwardClimb:
      return "forward-climb";
    case Action::kForwardLevel:
      return "forward-level";
    case Action::kForwardDescend:
      return "forward-descend";
    case Action::kStrafeLeft:
      return "strafe-left";
    case Action::kStrafeRight:
      return "strafe-right";
    case Action::kBackward:
      return "backward";
  }
  return "unknown";
}

ActionFrame makeActionFrame(const Vec3& ref, const Vec3& heading) {
  ActionFrame frame;
  const double horizontal = std::hypot(ref.x(), ref.y());
  if (horizontal >= kMinHorizontal) {
    frame.forward = Vec3(ref.x() / horizontal, ref.y() / horizontal, 0.0);
  } else {
    frame.forward = heading;
  }
  frame.left = Vec3(-frame.forward.y(), frame.forward.x(), 0.0);
  frame.elevation = (horizontal == 0.0 && ref.z() == 0.0) ? 0.0 : std::atan2(ref.z(), horizontal);
  return frame;
}

Vec3 actionDisplacement(Action a, const ActionFrame& frame, double delta) {
  const Vec3 up = Vec3::UnitZ();
  switch (a) {
    case Action::kForwardClimb: {
      const double b = std::max(kDiagonal, frame.elevation);
      return delta * (std::cos(b) * frame.forward + std::sin(b) * up);
    }
    case Action::kForwardLevel:
      return delta * frame.forward;
    case Action::kForwardDescend: {
      const double b = std::min(-kDiagonal, frame.elevation);
      return delta * (std::cos(b) * frame.forward + std::sin(b) * up);
    }
    case Action::kStrafeLeft:
      return delta * frame.left;
    case Action::kStrafeRight:
      return -delta * frame.left;
    case Action::kBackward:
      return -delta * frame.forward;
  }
  return Vec3::Zero();
}

std::array<Vec3, kNumActions> actionDisplacements(const ActionFrame& frame, double delta) {
  std::array<Vec3, kNumActions> out;
  for (int a = 0; a < kNumActions; ++a) {
    out[a] = actionDisplacement(static_cast<Action>(a), frame, delta);
  }
  return out;
}

}  // namespace utm
