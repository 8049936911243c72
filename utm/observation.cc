#include "utm/observation.h"

#include <cmath>

#include "utm/ego_observation.h"
#include "utm/encounter.h"
#include "utm/route_progress.h"

namespace utm {

namespace {

void put(std::span<float> out, int at, const Vec3& v) {
  out[at] = static_cast<float>(v.x());
  out[at + 1] = static_cast<float>(v.y());
  out[at + 2] = static_cast<float>(v.z());
}

/// Bearing of horizontal vector `rel` in the frame of unit heading `h` (angle from h, CCW).
void bearing(const Vec3& rel, const Vec3& h, float& sin_out, float& cos_out) {
  const double fwd = rel.x() * h.x() + rel.y() * h.y();
  const double left = -rel.x() * h.y() + rel.y() * h.x();
  const double n = std::hypot(fwd, left);
  sin_out = n > 1e-9 ? static_cast<float>(left / n) : 0.0f;
  cos_out = n > 1e-9 ? static_cast<float>(fwd / n) : 1.0f;
}

bool visible(const World& world, const SimState& state, int self, int other) {
  return cameraSees(world, state, self, other);
}

}  // namespace

bool onRemainingRoute(const World& world, const SimState& state, int self, const Vec3& q) {
  const AgentSpec& spec = world.agents[self];
  return distanceToRemainingRoute(spec, state.waypoint[self], state.pos[self], q) <=
         world.rules.pass_radius;
}

void buildHeroObservation(const World& world, const SimState& s, int self, int intruder,
                          int partner, std::span<float> out) noexcept {
  const SensorParams& sensors = world.sensors;
  const Vec3& p = s.pos[self];
  const Vec3 gps = p + s.gps_error[self];
  const Vec3& h = s.heading[self];
  put(out, kOwnX, gps);
  put(out, kOwnVx, s.vel[self]);
  out[kHeadingSin] = static_cast<float>(h.y());
  out[kHeadingCos] = static_cast<float>(h.x());

  if (visible(world, s, self, intruder)) {
    const Vec3 r = s.pos[intruder] - p;
    const Vec3 v = s.vel[intruder] - s.vel[self];
    const Encounter e = evaluateEncounter(r, v, world.sim.collision_radius, sensors.ttc_cap,
                                          world.sim.separation_shaping);
    put(out, kAdvRelX, r);
    put(out, kAdvRelVx, v);
    out[kAdvDistance] = static_cast<float>(e.distance);
    bearing(r, h, out[kAdvBearingSin], out[kAdvBearingCos]);
    out[kAdvTtc] = static_cast<float>(e.ttc);
    out[kAdvRisk] = static_cast<float>(e.risk);
    out[kThreatInRange] = e.distance <= world.sim.evasion_range ? 1.0f : 0.0f;
    out[kThreatOnPath] = onRemainingRoute(world, s, self, s.pos[intruder]) ? 1.0f : 0.0f;
  } else {
    put(out, kAdvRelX, Vec3::Zero());
    put(out, kAdvRelVx, Vec3::Zero());
    out[kAdvDistance] = static_cast<float>(sensors.camera_range);
    out[kAdvBearingSin] = 0.0f;
    out[kAdvBearingCos] = 0.0f;
    out[kAdvTtc] = static_cast<float>(sensors.ttc_cap);
    out[kAdvRisk] = 0.0f;
    out[kThreatInRange] = 0.0f;
    out[kThreatOnPath] = 0.0f;
  }

  if (sensors.v2v && partner >= 0 && partner != self && s.flying(partner)) {
    put(out, kFriendRelX, s.pos[partner] - p);
    put(out, kFriendRelVx, s.vel[partner] - s.vel[self]);
  } else {
    put(out, kFriendRelX, Vec3::Zero());
    put(out, kFriendRelVx, Vec3::Zero());
  }

  const AgentSpec& spec = world.agents[self];
  const Vec3 waypoint = spec.route.empty() ? spec.goal : spec.route[s.waypoint[self]];
  put(out, kWaypointRelX, waypoint - gps);

  const auto cl = world.clearance->sectors(p, h, sensors.lidar_range, world.airspace);
  for (int k = 0; k < 6; ++k) out[kClForward + k] = static_cast<float>(cl[k]);
}

void buildHeroObservation(const World& world, const SimState& state, int self,
                          std::span<float> out) noexcept {
  buildHeroObservation(world, state, self, world.adversary, world.friend_, out);
}

void buildAdversaryObservation(const World& world, const SimState& s, int self, int target,
                               std::span<float> out) noexcept {
  const SensorParams& sensors = world.sensors;
  const Vec3& p = s.pos[self];
  put(out, kAdvOwnX, p + s.gps_error[self]);
  put(out, kAdvOwnVx, s.vel[self]);
  if (visible(world, s, self, target)) {
    const Vec3 r = s.pos[target] - p;
    const Vec3 v = s.vel[target] - s.vel[self];
    const Encounter e = evaluateEncounter(r, v, world.sim.collision_radius, sensors.ttc_cap,
                                          world.sim.separation_shaping);
    put(out, kHeroRelX, r);
    put(out, kHeroRelVx, v);
    out[kHeroDistance] = static_cast<float>(e.distance);
    bearing(r, s.heading[self], out[kHeroBearingSin], out[kHeroBearingCos]);
    out[kHeroClosingSpeed] = static_cast<float>(e.closing_speed);
    out[kHeroTtc] = static_cast<float>(e.ttc);
    const bool cruise =
        std::abs(s.pos[target].z() - world.sim.cruise_altitude) <= kCruiseZoneHalfHeight;
    out[kHeroInCruiseZone] = cruise ? 1.0f : 0.0f;
  } else {
    put(out, kHeroRelX, Vec3::Zero());
    put(out, kHeroRelVx, Vec3::Zero());
    out[kHeroDistance] = static_cast<float>(sensors.camera_range);
    out[kHeroBearingSin] = 0.0f;
    out[kHeroBearingCos] = 0.0f;
    out[kHeroClosingSpeed] = 0.0f;
    out[kHeroTtc] = static_cast<float>(sensors.ttc_cap);
    out[kHeroInCruiseZone] = 0.0f;
  }
}

}  // namespace utm
