#include "utm/ego_observation.h"

#include <algorithm>
#include <cmath>

#include "utm/actions.h"
#include "utm/encounter.h"
#include "utm/observation.h"
#include "utm/rng.h"
#include "utm/route_progress.h"
#include "utm/sim_state.h"
#include "utm/step.h"

namespace utm {

namespace {

constexpr std::uint64_t kDropoutSalt = 0xd20b'0a7c'ca3e'0001ull;
/// passes_left of an adversary under AdversaryMode::kUnlimited.
constexpr double kUnlimitedPasses = 10.0;

/// Components of world vector `v` in frame (forward, left, up).
struct FrameView {
  Vec3 f, l;
  Vec3 operator()(const Vec3& v) const { return Vec3(v.dot(f), v.dot(l), v.z()); }
};

FrameView frameOf(const World& world, const SimState& s, int self, double* slope = nullptr) {
  const Vec3 ref = referenceDirection(world, s, self);
  const ActionFrame frame = makeActionFrame(ref, s.heading[self]);
  if (slope != nullptr) *slope = std::sin(frame.elevation);
  return {frame.forward, frame.left};
}

void put(std::span<float> out, int at, const Vec3& v) {
  out[at] = static_cast<float>(v.x());
  out[at + 1] = static_cast<float>(v.y());
  out[at + 2] = static_cast<float>(v.z());
}

void addVec(std::vector<Feature>& out, const std::string& prefix, const std::string& group,
            const std::string& unit, double lo, double hi) {
  for (const char* axis : {"fwd", "left", "up"}) {
    out.push_back({prefix + "_" + axis, group, unit, lo, hi});
  }
}

double timeToGo(const World& w, const SimState& s) {
  return std::max(0, w.sim.max_steps - s.step) * w.sim.dt;
}

}  // namespace

bool cameraSees(const World& world, const SimState& s, int self, int other) noexcept {
  if (other < 0 || other == self || !s.flying(other)) return false;
  if ((s.pos[other] - s.pos[self]).norm() > world.sensors.camera_range) return false;
  const double p = world.sensors.camera_dropout;
  if (p > 0.0 &&
      counterUniform(s.noise_key[self] ^ kDropoutSalt, static_cast<std::uint64_t>(s.step)) < p) {
    return false;
  }
  return true;
}

std::vector<Feature> egoHeroFeatureSchema(const World& w) {
  const double span = w.airspace.size().norm();
  const double gps = gpsErrorBound(w);
  const double speed = w.sim.move_delta / w.sim.dt;
  const double range = std::min(span, w.sensors.camera_range);
  const double horizon = w.sim.max_steps * w.sim.dt;
  std::vector<Feature> f;
  f.reserve(kEgoHeroObsDim);
  addVec(f, "own_vel", "own", "m/s", -speed, speed);
  f.push_back({"leg_slope", "own", "1", -1, 1});
  addVec(f, "waypoint", "goal", "m", -span - gps, span + gps);
  addVec(f, "goal", "goal", "m", -span - gps, span + gps);
  f.push_back({"route_remaining", "goal", "m", 0, 2 * span});
  f.push_back({"time_to_go", "own", "s", 0, horizon});
  f.push_back({"adv_visible", "adversary", "1", 0, 1});
  addVec(f, "adv_rel", "adversary", "m", -range, range);
  addVec(f, "adv_rel_vel", "adversary", "m/s", -2 * speed, 2 * speed);
  f.push_back({"adv_distance", "adversary", "m", 0, w.sensors.camera_range});
  f.push_back({"adv_ttc", "threat", "s", 0, w.sensors.ttc_cap});
  f.push_back({"adv_risk", "threat", "1", 0, 1});
  f.push_back({"adv_closing_speed", "threat", "m/s", -2 * speed, 2 * speed});
  f.push_back({"adv_miss_distance", "threat", "m", 0, w.sensors.camera_range});
  f.push_back({"threat_in_range", "threat", "1", 0, 1});
  f.push_back({"threat_on_path", "threat", "1", 0, 1});
  addVec(f, "friend_rel", "friend", "m", -span, span);
  addVec(f, "friend_rel_vel", "friend", "m/s", -2 * speed, 2 * speed);
  for (const char* name : {"cl_forward", "cl_back", "cl_left", "cl_right", "cl_up", "cl_down"}) {
    f.push_back({name, "clearance", "m", 0, w.sensors.lidar_range});
  }
  f.push_back({"altitude", "own", "m", -gps, w.airspace.size().z() + gps});
  return f;
}

std::vector<Feature> egoAdversaryFeatureSchema(const World& w) {
  const double span = w.airspace.size().norm();
  const double gps = gpsErrorBound(w);
  const double speed = w.sim.move_delta / w.sim.dt;
  const double range = std::min(span, w.sensors.camera_range);
  std::vector<Feature> f;
  f.reserve(kEgoAdversaryObsDim);
  addVec(f, "own_vel", "own", "m/s", -speed, speed);
  f.push_back({"time_to_go", "own", "s", 0, w.sim.max_steps * w.sim.dt});
  f.push_back({"passes_left", "own", "1", 0, kUnlimitedPasses});
  f.push_back({"hero_visible", "hero", "1", 0, 1});
  f.push_back({"hero_rel_fwd", "hero", "m", 0, range});
  f.push_back({"hero_rel_up", "hero", "m", -range, range});
  addVec(f, "hero_rel_vel", "hero", "m/s", -2 * speed, 2 * speed);
  f.push_back({"hero_distance", "hero", "m", 0, w.sensors.camera_range});
  f.push_back({"hero_closing_speed", "threat", "m/s", -2 * speed, 2 * speed});
  f.push_back({"hero_ttc", "threat", "s", 0, w.sensors.ttc_cap});
  f.push_back({"hero_miss_distance", "threat", "m", 0, w.sensors.camera_range});
  f.push_back({"hero_in_cruise_zone", "threat", "1", 0, 1});
  addVec(f, "hero_waypoint", "hero", "m", -span, span);
  f.push_back({"altitude", "own", "m", -gps, w.airspace.size().z() + gps});
  return f;
}

void buildEgoHeroObservation(const World& w, const SimState& s, int self, int intruder, int partner,
                             std::span<float> out) noexcept {
  const SensorParams& sensors = w.sensors;
  const Vec3& p = s.pos[self];
  const Vec3 gps = p + s.gps_error[self];
  double slope = 0.0;
  const FrameView view = frameOf(w, s, self, &slope);
  const AgentSpec& spec = w.agents[self];
  const int next = s.waypoint[self];
  const Vec3 waypoint = spec.route.empty() ? spec.goal : spec.route[next];

  put(out, kEgoVelF, view(s.vel[self]));
  out[kEgoLegSlope] = static_cast<float>(slope);
  put(out, kEgoWaypointF, view(waypoint - gps));
  put(out, kEgoGoalF, view(spec.goal - gps));
  out[kEgoRouteRemaining] = static_cast<float>(remainingRouteLength(spec, next, p));
  out[kEgoTimeToGo] = static_cast<float>(timeToGo(w, s));

  if (cameraSees(w, s, self, intruder)) {
    const Vec3 r = s.pos[intruder] - p;
    const Vec3 v = s.vel[intruder] - s.vel[self];
    const Encounter e =
        evaluateEncounter(r, v, w.sim.collision_radius, sensors.ttc_cap, w.sim.separation_shaping);
    out[kEgoAdvVisible] = 1.0f;
    put(out, kEgoAdvRelF, view(r));
    put(out, kEgoAdvRelVelF, view(v));
    out[kEgoAdvDistance] = static_cast<float>(e.distance);
    out[kEgoAdvTtc] = static_cast<float>(e.ttc);
    out[kEgoAdvRisk] = static_cast<float>(e.risk);
    out[kEgoAdvClosingSpeed] = static_cast<float>(e.closing_speed);
    out[kEgoAdvMissDistance] = static_cast<float>(std::min(e.d_cpa, sensors.camera_range));
    out[kEgoThreatInRange] = e.distance <= w.sim.evasion_range ? 1.0f : 0.0f;
    out[kEgoThreatOnPath] = onRemainingRoute(w, s, self, s.pos[intruder]) ? 1.0f : 0.0f;
  } else {
    out[kEgoAdvVisible] = 0.0f;
    put(out, kEgoAdvRelF, Vec3::Zero());
    put(out, kEgoAdvRelVelF, Vec3::Zero());
    out[kEgoAdvDistance] = static_cast<float>(sensors.camera_range);
    out[kEgoAdvTtc] = static_cast<float>(sensors.ttc_cap);
    out[kEgoAdvRisk] = 0.0f;
    out[kEgoAdvClosingSpeed] = 0.0f;
    out[kEgoAdvMissDistance] = static_cast<float>(sensors.camera_range);
    out[kEgoThreatInRange] = 0.0f;
    out[kEgoThreatOnPath] = 0.0f;
  }

  if (sensors.v2v && partner >= 0 && partner != self && s.flying(partner)) {
    put(out, kEgoFriendRelF, view(s.pos[partner] - p));
    put(out, kEgoFriendRelVelF, view(s.vel[partner] - s.vel[self]));
  } else {
    put(out, kEgoFriendRelF, Vec3::Zero());
    put(out, kEgoFriendRelVelF, Vec3::Zero());
  }

  const auto cl = w.clearance->sectors(p, view.f, sensors.lidar_range, w.airspace);
  for (int k = 0; k < 6; ++k) out[kEgoClForward + k] = static_cast<float>(cl[k]);
  out[kEgoAltitude] = static_cast<float>(gps.z() - w.airspace.lo.z());
}

void buildEgoAdversaryObservation(const World& w, const SimState& s, int self, int target,
                                  std::span<float> out) noexcept {
  const SensorParams& sensors = w.sensors;
  const Vec3& p = s.pos[self];
  const FrameView view = frameOf(w, s, self);
  put(out, kEgoAVelF, view(s.vel[self]));
  out[kEgoATimeToGo] = static_cast<float>(timeToGo(w, s));
  double left = kUnlimitedPasses;
  if (w.rules.mode == AdversaryMode::kSingleAttack) left = 1 - s.passes[self];
  if (w.rules.mode == AdversaryMode::kPersistent) left = w.rules.max_passes - s.passes[self];
  out[kEgoAPassesLeft] = static_cast<float>(std::max(0.0, left));
  if (cameraSees(w, s, self, target)) {
    const Vec3 r = s.pos[target] - p;
    const Vec3 v = s.vel[target] - s.vel[self];
    const Encounter e =
        evaluateEncounter(r, v, w.sim.collision_radius, sensors.ttc_cap, w.sim.separation_shaping);
    const Vec3 rel = view(r);
    out[kEgoAHeroVisible] = 1.0f;
    out[kEgoAHeroRelF] = static_cast<float>(rel.x());
    out[kEgoAHeroRelU] = static_cast<float>(rel.z());
    put(out, kEgoAHeroRelVelF, view(v));
    out[kEgoAHeroDistance] = static_cast<float>(e.distance);
    out[kEgoAHeroClosingSpeed] = static_cast<float>(e.closing_speed);
    out[kEgoAHeroTtc] = static_cast<float>(e.ttc);
    out[kEgoAHeroMissDistance] = static_cast<float>(std::min(e.d_cpa, sensors.camera_range));
    const bool cruise =
        std::abs(s.pos[target].z() - w.sim.cruise_altitude) <= kCruiseZoneHalfHeight;
    out[kEgoAHeroInCruiseZone] = cruise ? 1.0f : 0.0f;
    const AgentSpec& hero = w.agents[target];
    const Vec3 next = hero.route.empty() ? hero.goal : hero.route[s.waypoint[target]];
    put(out, kEgoAHeroWaypointF, view(next - s.pos[target]));
  } else {
    out[kEgoAHeroVisible] = 0.0f;
    out[kEgoAHeroRelF] = 0.0f;
    out[kEgoAHeroRelU] = 0.0f;
    put(out, kEgoAHeroRelVelF, Vec3::Zero());
    out[kEgoAHeroDistance] = static_cast<float>(sensors.camera_range);
    out[kEgoAHeroClosingSpeed] = 0.0f;
    out[kEgoAHeroTtc] = static_cast<float>(sensors.ttc_cap);
    out[kEgoAHeroMissDistance] = static_cast<float>(sensors.camera_range);
    out[kEgoAHeroInCruiseZone] = 0.0f;
    put(out, kEgoAHeroWaypointF, Vec3::Zero());
  }
  out[kEgoAAltitude] = static_cast<float>(p.z() + s.gps_error[self].z() - w.airspace.lo.z());
}

}  // namespace utm
