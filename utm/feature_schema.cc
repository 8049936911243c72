#include "utm/feature_schema.h"

#include <algorithm>

#include "utm/sim_state.h"

namespace utm {

namespace {

struct Bounds {
  Vec3 lo, hi;   // airspace
  double span;   // largest relative distance [m]
  double speed;  // largest speed of one drone [m/s]
  double range;  // camera range [m]
  double lidar;  // LiDAR range [m]
  double ttc;    // TTC cap [s]
  double gps;    // largest GPS error of one axis [m] (gpsErrorBound)
};

Bounds boundsOf(const World& w) {
  Bounds b;
  b.lo = w.airspace.lo;
  b.hi = w.airspace.hi;
  b.span = w.airspace.size().norm();
  b.speed = w.sim.move_delta / w.sim.dt;
  b.range = w.sensors.camera_range;
  b.lidar = w.sensors.lidar_range;
  b.ttc = w.sensors.ttc_cap;
  b.gps = gpsErrorBound(w);
  return b;
}

void addVec(std::vector<Feature>& out, const std::string& prefix, const std::string& group,
            const std::string& unit, const Vec3& lo, const Vec3& hi) {
  const char* axes[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) out.push_back({prefix + "_" + axes[k], group, unit, lo[k], hi[k]});
}

Vec3 all(double v) { return Vec3(v, v, v); }

}  // namespace

std::vector<Feature> heroFeatureSchema(const World& world) {
  const Bounds b = boundsOf(world);
  const double rel = std::min(b.span, b.range);
  std::vector<Feature> f;
  f.reserve(kHeroObsDim);
  addVec(f, "own_pos", "own", "m", b.lo - all(b.gps), b.hi + all(b.gps));
  addVec(f, "own_vel", "own", "m/s", all(-b.speed), all(b.speed));
  f.push_back({"heading_sin", "own", "1", -1, 1});
  f.push_back({"heading_cos", "own", "1", -1, 1});
  addVec(f, "adv_rel_pos", "adversary", "m", all(-rel), all(rel));
  addVec(f, "adv_rel_vel", "adversary", "m/s", all(-2 * b.speed), all(2 * b.speed));
  f.push_back({"adv_distance", "adversary", "m", 0, b.range});
  f.push_back({"adv_bearing_sin", "adversary", "1", -1, 1});
  f.push_back({"adv_bearing_cos", "adversary", "1", -1, 1});
  f.push_back({"adv_ttc", "threat", "s", 0, b.ttc});
  f.push_back({"adv_risk", "threat", "1", 0, 1});
  addVec(f, "friend_rel_pos", "friend", "m", all(-b.span), all(b.span));
  addVec(f, "friend_rel_vel", "friend", "m/s", all(-2 * b.speed), all(2 * b.speed));
  addVec(f, "waypoint_rel", "goal", "m", all(-b.span - b.gps), all(b.span + b.gps));
  for (const char* name : {"cl_forward", "cl_back", "cl_left", "cl_right", "cl_up", "cl_down"}) {
    f.push_back({name, "clearance", "m", 0, b.lidar});
  }
  f.push_back({"threat_in_range", "threat", "1", 0, 1});
  f.push_back({"threat_on_path", "threat", "1", 0, 1});
  return f;
}

std::vector<Feature> adversaryFeatureSchema(const World& world) {
  const Bounds b = boundsOf(world);
  const double rel = std::min(b.span, b.range);
  std::vector<Feature> f;
  f.reserve(kAdversaryObsDim);
  addVec(f, "own_pos", "own", "m", b.lo - all(b.gps), b.hi + all(b.gps));
  addVec(f, "own_vel", "own", "m/s", all(-b.speed), all(b.speed));
  addVec(f, "hero_rel_pos", "hero", "m", all(-rel), all(rel));
  addVec(f, "hero_rel_vel", "hero", "m/s", all(-2 * b.speed), all(2 * b.speed));
  f.push_back({"hero_distance", "hero", "m", 0, b.range});
  f.push_back({"hero_bearing_sin", "hero", "1", -1, 1});
  f.push_back({"hero_bearing_cos", "hero", "1", -1, 1});
  f.push_back({"hero_closing_speed", "threat", "m/s", -2 * b.speed, 2 * b.speed});
  f.push_back({"hero_ttc", "threat", "s", 0, b.ttc});
  f.push_back({"hero_in_cruise_zone", "threat", "1", 0, 1});
  return f;
}

}  // namespace utm
