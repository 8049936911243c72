#include "utm/template_frame.h"

#include <algorithm>
#include <cmath>

#include "utm/feature_schema.h"

namespace utm {

namespace {

Vec3 horizontal(const Vec3& v) { return Vec3(v.x(), v.y(), 0.0); }

/// Horizontal length [m] of the remaining route from `pos` through route[next..].
double remainingHorizontalLength(const AgentSpec& spec, int next, const Vec3& pos) {
  double length = 0.0;
  Vec3 prev = pos;
  for (int k = next; k < static_cast<int>(spec.route.size()); ++k) {
    length += horizontal(spec.route[k] - prev).norm();
    prev = spec.route[k];
  }
  return length;
}

/// Horizontal unit direction of travel: toward the first remaining waypoint more than 1 m away
/// horizontally, else toward the goal, else the heading (else +x).
Vec3 routeDirection(const AgentSpec& spec, int next, const Vec3& pos, const Vec3& heading) {
  for (int k = next; k < static_cast<int>(spec.route.size()); ++k) {
    const Vec3 d = horizontal(spec.route[k] - pos);
    if (d.norm() > 1.0) return d.normalized();
  }
  const Vec3 g = horizontal(spec.goal - pos);
  if (g.norm() > 1e-6) return g.normalized();
  const Vec3 h = horizontal(heading);
  return h.norm() > 1e-9 ? h.normalized() : Vec3::UnitX();
}

/// Rotation about z taking horizontal unit `from` onto horizontal unit `to`.
struct Yaw {
  double c = 1.0, s = 0.0;
  Yaw(const Vec3& from, const Vec3& to)
      : c(from.x() * to.x() + from.y() * to.y()), s(from.x() * to.y() - from.y() * to.x()) {}
  Vec3 operator()(const Vec3& v) const {
    return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
  }
};

Vec3 get(std::span<const float> obs, int at) { return Vec3(obs[at], obs[at + 1], obs[at + 2]); }

void put(std::span<float> obs, int at, const Vec3& v) {
  obs[at] = static_cast<float>(v.x());
  obs[at + 1] = static_cast<float>(v.y());
  obs[at + 2] = static_cast<float>(v.z());
}

void rotate(std::span<float> obs, int at, const Yaw& r) { put(obs, at, r(get(obs, at))); }

}  // namespace

void toTemplateFrame(const World& world, const SimState& s, int self, const TemplateGeometry& g,
                     std::span<float> obs) noexcept {
  const AgentSpec& spec = world.agents[self];
  const int next = s.waypoint[self];
  const Vec3 gps = get(obs, kOwnX);  // as the drone senses itself
  const Vec3 u = routeDirection(spec, next, gps, s.heading[self]);
  const Vec3 template_dir = horizontal(g.goal - g.start).normalized();
  const double template_len = horizontal(g.goal - g.start).norm();
  const Yaw r(u, template_dir);
  const double cruise = spec.route.empty() ? g.cruise_altitude : spec.route.front().z();
  const double z_scale = cruise > 1e-6 ? g.cruise_altitude / cruise : 1.0;

  // Route quantities: own position on the template's start-goal line, scaled altitude.
  const double to_go = std::min(remainingHorizontalLength(spec, next, gps), template_len);
  const Vec3 own_t(g.goal.x() - to_go * template_dir.x(), g.goal.y() - to_go * template_dir.y(),
                   gps.z() * z_scale);
  put(obs, kOwnX, own_t);
  Vec3 wp = r(horizontal(get(obs, kWaypointRelX)));
  if (wp.norm() > to_go) wp *= to_go / wp.norm();
  wp.z() = obs[kWaypointRelZ] * z_scale;
  put(obs, kWaypointRelX, wp);

  // Local quantities: rotation only.
  rotate(obs, kOwnVx, r);
  const Vec3 h = r(Vec3(obs[kHeadingCos], obs[kHeadingSin], 0.0));
  obs[kHeadingSin] = static_cast<float>(h.y());
  obs[kHeadingCos] = static_cast<float>(h.x());
  rotate(obs, kAdvRelX, r);
  rotate(obs, kAdvRelVx, r);
  rotate(obs, kFriendRelX, r);
  rotate(obs, kFriendRelVx, r);

  // Clearances: the nearer of the real sector and the template boundary in that sector.
  const Vec3 fwd = horizontal(h).norm() > 1e-9 ? horizontal(h).normalized() : Vec3::UnitX();
  const Vec3 left(-fwd.y(), fwd.x(), 0.0);
  const Vec3 dirs[6] = {fwd, -fwd, left, -left, Vec3::UnitZ(), -Vec3::UnitZ()};
  for (int k = 0; k < 6; ++k) {
    const double boundary = g.airspace.exitDistance(own_t, dirs[k]);
    obs[kClForward + k] = static_cast<float>(std::min<double>(obs[kClForward + k], boundary));
  }
}

}  // namespace utm
