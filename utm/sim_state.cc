#include "utm/sim_state.h"

namespace utm {

const char* episodeStatusName(EpisodeStatus s) {
  switch (s) {
    case EpisodeStatus::kRunning:
      return "running";
    case EpisodeStatus::kGoalReached:
      return "goal";
    case EpisodeStatus::kCollision:
      return "collision";
    case EpisodeStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

namespace {

Vec3 horizontalUnit(const Vec3& v, const Vec3& fallback) {
  const Vec3 h(v.x(), v.y(), 0.0);
  const double n = h.norm();
  return n > 1e-9 ? Vec3(h / n) : fallback;
}

}  // namespace

SimState resetState(const World& world, std::uint64_t seed) {
  const int n = world.size();
  SimState s;
  s.rng = Rng(seed);
  s.pos.resize(n);
  s.vel.assign(n, Vec3::Zero());
  s.heading.resize(n);
  s.gps_error.assign(n, Vec3::Zero());
  s.status.assign(n, AgentStatus::kFlying);
  s.waypoint.assign(n, 0);
  s.flown.assign(n, 0.0);
  s.geofence_hits.assign(n, 0);
  s.passes.assign(n, 0);
  s.in_pass.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const AgentSpec& a = world.agents[i];
    Vec3 p = a.start;
    if (world.start_jitter > 0.0) {
      p.x() += s.rng.uniform(-world.start_jitter, world.start_jitter);
      p.y() += s.rng.uniform(-world.start_jitter, world.start_jitter);
      p = p.cwiseMax(world.airspace.lo).cwiseMin(world.airspace.hi);
    }
    s.pos[i] = p;
  }
  for (int i = 0; i < n; ++i) {
    const AgentSpec& a = world.agents[i];
    const int chased = a.role == Role::kAdversary ? world.adversaryTarget(i) : -1;
    const Vec3 target = chased >= 0 ? s.pos[chased] : a.goal;
    s.heading[i] = horizontalUnit(target - s.pos[i], Vec3::UnitX());
  }
  if (world.sensors.gps_sigma > 0.0) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) s.gps_error[i][k] = s.rng.normal(0.0, world.sensors.gps_sigma);
    }
  }
  return s;
}

}  // namespace utm
