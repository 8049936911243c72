#include "utm/fleet_step.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "utm/route_progress.h"
#include "utm/step.h"

namespace utm {

const char* flightKindName(FlightKind k) {
  switch (k) {
    case FlightKind::kCooperative:
      return "cooperative";
    case FlightKind::kNonCooperative:
      return "noncooperative";
    case FlightKind::kInterceptor:
      return "interceptor";
  }
  return "unknown";
}

void Fleet::validate() const {
  const std::size_t n = world.agents.size();
  if (kind.size() != n || depart_step.size() != n || partner.size() != n ||
      expire_step.size() != n) {
    throw std::invalid_argument("Fleet: per-drone vectors must have " + std::to_string(n) +
                                " entries");
  }
  if (max_steps < 1) throw std::invalid_argument("Fleet: max_steps must be >= 1");
  for (std::size_t i = 0; i < n; ++i) {
    const int p = partner[i], t = world.agents[i].target;
    if (p < -1 || p >= static_cast<int>(n) || p == static_cast<int>(i)) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) + " has partner " +
                                  std::to_string(p));
    }
    const bool interceptor = kind[i] == FlightKind::kInterceptor;
    if (t < -1 || t >= static_cast<int>(n) || t == static_cast<int>(i) || interceptor != (t >= 0)) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) + " has target " +
                                  std::to_string(t));
    }
    if (interceptor != (world.agents[i].role == Role::kAdversary)) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) +
                                  (interceptor ? " is an interceptor without role Adversary"
                                               : " has role Adversary but is no interceptor"));
    }
    if (depart_step[i] < 0) throw std::invalid_argument("Fleet: negative depart_step");
    if (world.agents[i].route.empty()) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) + " has no route");
    }
  }
  conflict.Validate();
}

FleetSim::FleetSim(const Fleet& fleet, std::uint64_t seed, DetectionMode mode)
    : fleet_(fleet), detector_(fleet.conflict, mode) {
  fleet_.validate();
  state_ = resetState(fleet_.world, seed);
  const int n = fleet_.size();
  metrics_.Reserve(n);
  departure_order_.resize(n);
  std::iota(departure_order_.begin(), departure_order_.end(), 0);
  std::stable_sort(departure_order_.begin(), departure_order_.end(),
                   [&](int a, int b) { return fleet_.depart_step[a] < fleet_.depart_step[b]; });
  for (int i = 0; i < n; ++i) {
    state_.status[i] = AgentStatus::kScheduled;
    state_.vel[i] = Vec3::Zero();
  }
  active_.assign(n, 0);
  geofence_.assign(n, 0);
  ended_.assign(n, 0);
}

void FleetSim::endFlight(int i, bool reached) {
  if (ended_[i] || !fleet_.isFlight(i)) return;
  ended_[i] = 1;
  const AgentSpec& a = fleet_.world.agents[i];
  const double dt = fleet_.world.sim.dt;
  const double speed = fleet_.world.sim.move_delta / dt;
  FlightResult r;
  r.reached_goal = reached;
  r.flown_length_m = state_.flown[i];
  r.nominal_length_m = a.nominal_length;
  r.flight_time_s = std::max(0, state_.step - fleet_.depart_step[i]) * dt;
  r.nominal_time_s = a.nominal_length / speed;
  metrics_.EndFlight(static_cast<std::size_t>(i), r);
}

void FleetSim::sense() {
  const int n = fleet_.size();
  while (next_departure_ < departure_order_.size() &&
         fleet_.depart_step[departure_order_[next_departure_]] <= state_.step) {
    const int i = departure_order_[next_departure_++];
    if (state_.status[i] == AgentStatus::kScheduled) state_.status[i] = AgentStatus::kFlying;
  }
  airborne_ = 0;
  for (int i = 0; i < n; ++i) {
    active_[i] = state_.flying(i) ? 1 : 0;
    airborne_ += active_[i];
  }
  peak_airborne_ = std::max(peak_airborne_, airborne_);
  const auto enc = detector_.Detect(state_.pos, state_.vel, active_);
  filtered_.clear();
  for (const PairEncounter& e : enc) {
    if (fleet_.partner[e.i] == e.j && !e.collision()) continue;
    filtered_.push_back(e);
  }
  metrics_.Step(filtered_, fleet_.world.sim.dt, geofence_);
  for (const PairEncounter& e : filtered_) {
    if (!e.collision()) continue;
    for (const int k : {e.i, e.j}) {
      if (state_.status[k] != AgentStatus::kFlying) continue;
      state_.status[k] = AgentStatus::kCrashed;
      state_.vel[k] = Vec3::Zero();
      endFlight(k, false);
    }
  }
}

void FleetSim::advance(std::span<const int> actions) {
  const World& w = fleet_.world;
  const int n = fleet_.size();
  const double tolerance = 0.5 * w.sim.move_delta;
  StepEvents ev;
  for (int i = 0; i < n; ++i) {
    geofence_[i] = 0;
    if (!state_.flying(i)) continue;
    const int hits = state_.geofence_hits[i];
    moveDrone(w, state_, i, i < static_cast<int>(actions.size()) ? actions[i] : -1, ev);
    const bool outside = fleet_.tube && !fleet_.tube->contains(state_.pos[i]);
    geofence_[i] = state_.geofence_hits[i] != hits || outside ? 1 : 0;
    if (state_.status[i] == AgentStatus::kCrashed) {
      state_.vel[i] = Vec3::Zero();
      endFlight(i, false);
    }
  }
  const double pass_radius = w.rules.pass_radius;
  for (int i = 0; i < n; ++i) {
    if (!state_.flying(i)) continue;
    const AgentSpec& a = w.agents[i];
    if (fleet_.kind[i] == FlightKind::kInterceptor) {
      const int t = fleet_.target(i);
      bool stop = !state_.flying(t) ||
                  (fleet_.expire_step[i] >= 0 && state_.step + 1 >= fleet_.expire_step[i]);
      const double d = (state_.pos[t] - state_.pos[i]).norm();
      if (d < pass_radius) {
        state_.in_pass[i] = 1;
      } else if (state_.in_pass[i]) {
        state_.in_pass[i] = 0;
        ++state_.passes[i];
        stop = true;  // single attack per interceptor
      }
      if (stop) {
        state_.status[i] = AgentStatus::kInactive;
        state_.vel[i] = Vec3::Zero();
      }
      continue;
    }
    state_.waypoint[i] = advanceWaypoint(a, state_.waypoint[i], state_.pos[i], tolerance);
    if (state_.waypoint[i] + 1 == static_cast<int>(a.route.size()) &&
        (state_.pos[i] - a.goal).norm() <= w.sim.goal_radius) {
      state_.status[i] = AgentStatus::kLanded;
      state_.vel[i] = Vec3::Zero();
      ++state_.step;  // flight time counts this step
      endFlight(i, true);
      --state_.step;
    }
  }
  ++state_.step;
  state_.time = state_.step * w.sim.dt;
  if (w.sensors.gps_sigma > 0.0) {
    for (int i = 0; i < n; ++i) {
      if (!state_.flying(i)) continue;
      for (int k = 0; k < 3; ++k)
        state_.gps_error[i][k] = state_.rng.normal(0.0, w.sensors.gps_sigma);
    }
  }
}

bool FleetSim::done() const {
  if (state_.step >= fleet_.max_steps) return true;
  if (next_departure_ < departure_order_.size()) return false;
  for (int i = 0; i < fleet_.size(); ++i) {
    if (state_.flying(i)) return false;
  }
  return true;
}

void FleetSim::finish() {
  if (finished_) return;
  finished_ = true;
  for (int i = 0; i < fleet_.size(); ++i) {
    if (!ended_[i] && fleet_.isFlight(i)) endFlight(i, false);
  }
}

}  // namespace utm
