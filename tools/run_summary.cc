#include "tools/run_summary.h"

#include <cmath>

namespace utm::tools {

namespace {

/// JSON number, or null for infinities (no drone of that kind was present).
nlohmann::ordered_json distanceOrNull(double d) {
  return std::isfinite(d) ? nlohmann::ordered_json(d) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json runSummaryJson(const World& world, std::uint64_t seed,
                                      const policy::EpisodeStats& st) {
  nlohmann::ordered_json j;
  j["scenario"] = world.name;
  j["seed"] = seed;
  j["episodes"] = st.episodes;
  j["goals"] = st.goals;
  j["collisions"] = st.collisions;
  j["timeouts"] = st.timeouts;
  j["goal_rate"] = st.goalRate();
  j["collision_rate"] = st.collisionRate();
  j["timeout_rate"] = st.timeoutRate();
  j["collisions_adversary"] = st.adversary_collisions;
  j["collisions_friend"] = st.friend_collisions;
  j["collisions_obstacle"] = st.obstacle_collisions;
  j["evasion_rate"] = st.evasionRate();
  j["min_separation_m"] = distanceOrNull(st.minSeparation());
  j["min_separation_adversary_m"] = distanceOrNull(st.min_sep_adversary);
  j["min_separation_friend_m"] = distanceOrNull(st.min_sep_friend);
  j["mean_steps"] = st.meanSteps();
  j["geofence_violations"] = st.geofence_hits;
  j["adversary_passes"] = st.passes;
  return j;
}

}  // namespace utm::tools
