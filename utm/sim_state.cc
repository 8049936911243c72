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

// Separates the start-jitter stream of a drone from its GPS stream.
constexpr std::uint64_t kJitterSalt = 0x5851f42d4c957f2dULL;

Vec3 horizontalUnit(const Vec3& v, const Vec3& fallback) {
  const Vec3 h(v.x(), v.y(), 0.0);
  const double n = h.norm();
  return n > 1e-9 ? Vec3(h / n) : fallback;
}

}  // namespace

SimState resetState(const World& world, std::uint64_t seed) {
  const int n = world.size();
  SimState s;
  s.pos.resize(n);
  s.vel.assign(n, Vec3::Zero());
  s.heading.resize(n);
  s.gps_error.assign(n, Vec3::Zero());
  s.status.resize(n);
  s.waypoint.assign(n, 0);
  s.flown.assign(n, 0.0);
  s.geofence_hits.assign(n, 0);
  s.passes.assign(n, 0);
  s.in_pass.assign(n, 0);
  s.noise_key.resize(n);
  for (int i = 0; i < n; ++i) {
    const AgentSpec& a = world.agents[i];
    s.noise_key[i] = deriveSeed(seed, hashName(a.id));
    s.status[i] = a.depart_step > 0 ? AgentStatus::kScheduled : AgentStatus::kFlying;
    Vec3 p = a.start;
    if (world.start_jitter > 0.0) {
      const std::uint64_t jitter_key = s.noise_key[i] ^ kJitterSalt;
      p.x() += world.start_jitter * (2.0 * counterUniform(jitter_key, 0) - 1.0);
      p.y() += world.start_jitter * (2.0 * counterUniform(jitter_key, 1) - 1.0);
      p = p.cwiseMax(world.airspace.lo).cwiseMin(world.airspace.hi);
    }
    s.pos[i] = p;
  }
  s.prev_pos = s.pos;
  for (int i = 0; i < n; ++i) {
    const AgentSpec& a = world.agents[i];
    const int chased = a.role == Role::kAdversary ? world.adversaryTarget(i) : -1;
    const Vec3 target = chased >= 0 ? s.pos[chased] : a.goal;
    s.heading[i] = horizontalUnit(target - s.pos[i], Vec3::UnitX());
  }
  drawGpsErrors(world, s);
  return s;
}

void drawGpsErrors(const World& world, SimState& s) {
  const double sigma = world.sensors.gps_sigma;
  if (!(sigma > 0.0)) return;
  const auto base = 3 * static_cast<std::uint64_t>(s.step);
  for (int i = 0; i < world.size(); ++i) {
    if (!s.flying(i)) continue;
    for (int k = 0; k < 3; ++k) {
      s.gps_error[i][k] =
          sigma * counterNormal(s.noise_key[i], base + static_cast<std::uint64_t>(k));
    }
  }
}

double gpsErrorBound(const World& world) {
  return world.sensors.gps_sigma > 0.0 ? kCounterNormalMax * world.sensors.gps_sigma : 0.0;
}

}  // namespace utm
