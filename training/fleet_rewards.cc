#include "training/fleet_rewards.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "utm/route_progress.h"

namespace utm::training {

void FleetRewards::validate() const {
  auto check = [](bool ok, const char* name, double v) {
    if (!ok) {
      throw std::invalid_argument(std::string("FleetRewards: ") + name + " = " + std::to_string(v) +
                                  " is out of range");
    }
  };
  check(progress_per_m >= 0, "progress_per_m", progress_per_m);
  check(step_penalty >= 0, "step_penalty", step_penalty);
  check(los_weight >= 0, "los_weight", los_weight);
  check(los_base >= 0, "los_base", los_base);
  check(nmac_weight >= 0, "nmac_weight", nmac_weight);
  check(geofence >= 0, "geofence", geofence);
  check(drift_weight >= 0, "drift_weight", drift_weight);
  check(drift_tolerance_m > 0, "drift_tolerance_m", drift_tolerance_m);
  check(goal >= 0, "goal", goal);
  check(collision <= 0, "collision", collision);
}

FleetRewardTracker::FleetRewardTracker(const Fleet& fleet, FleetRewards rewards)
    : fleet_(fleet), rewards_(rewards) {
  rewards_.validate();
  const auto n = static_cast<std::size_t>(fleet.size());
  remaining_.assign(n, 0.0);
  geofence_hits_.assign(n, 0);
  flying_.assign(n, 0);
  los_.assign(n, 0.0);
  nmac_.assign(n, 0);
}

double FleetRewardTracker::crossTrack(const Fleet& fleet, const SimState& s, int i) {
  const AgentSpec& spec = fleet.world.agents[i];
  if (spec.route.empty()) return 0.0;
  const int next = s.waypoint[i];
  const Vec3 a = next > 0 ? spec.route[next - 1] : spec.start;
  return distanceToSegment(a, spec.route[next], s.pos[i]);
}

void FleetRewardTracker::before(const FleetSim& sim) {
  const SimState& s = sim.state();
  for (int i = 0; i < fleet_.size(); ++i) {
    flying_[i] = s.flying(i) ? 1 : 0;
    if (!flying_[i]) continue;
    remaining_[i] = remainingRouteLength(fleet_.world.agents[i], s.waypoint[i], s.pos[i]);
    geofence_hits_[i] = s.geofence_hits[i];
  }
}

void FleetRewardTracker::after(const FleetSim& sim, std::span<float> rewards) {
  const SimState& s = sim.state();
  const FleetRewards& w = rewards_;
  std::fill(los_.begin(), los_.end(), 0.0);
  std::fill(nmac_.begin(), nmac_.end(), 0);
  for (const PairEncounter& e : sim.encounters()) {
    if (fleet_.partner[e.i] == e.j) continue;
    if (e.loss()) {
      const double pen = w.los_base + e.severity;
      los_[e.i] = std::max(los_[e.i], pen);
      los_[e.j] = std::max(los_[e.j], pen);
    }
    if (e.nmac()) nmac_[e.i] = nmac_[e.j] = 1;
  }
  for (int i = 0; i < fleet_.size(); ++i) {
    if (!flying_[i]) {
      rewards[i] = 0.0f;
      continue;
    }
    const AgentSpec& spec = fleet_.world.agents[i];
    double r = -w.step_penalty - w.los_weight * los_[i] - w.nmac_weight * nmac_[i];
    switch (s.status[i]) {
      case AgentStatus::kLanded:
        r += w.progress_per_m * remaining_[i] + w.goal;
        break;
      case AgentStatus::kCrashed:
        r += w.collision;
        break;
      default: {
        r += w.progress_per_m *
             (remaining_[i] - remainingRouteLength(spec, s.waypoint[i], s.pos[i]));
        const bool outside = s.geofence_hits[i] > geofence_hits_[i] ||
                             (fleet_.tube.has_value() && !fleet_.tube->contains(s.pos[i]));
        if (outside) r -= w.geofence;
        const double d = crossTrack(fleet_, s, i);
        if (d > w.drift_tolerance_m) {
          r -= w.drift_weight * std::min(1.0, (d - w.drift_tolerance_m) / w.drift_tolerance_m);
        }
        break;
      }
    }
    rewards[i] = static_cast<float>(r);
  }
}

}  // namespace utm::training
