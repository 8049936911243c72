#include "utm/fleet_step.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>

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
  if (kind.size() != n || partner.size() != n) {
    throw std::invalid_argument("Fleet: per-drone vectors must have " + std::to_string(n) +
                                " entries");
  }
  if (max_steps < 1) throw std::invalid_argument("Fleet: max_steps must be >= 1");
  if (world.hero != -1) throw std::invalid_argument("Fleet: world.hero must be -1");
  if (world.sim.collision_scope != CollisionScope::kAllPairs) {
    throw std::invalid_argument("Fleet: world.sim.collision_scope must be kAllPairs");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const AgentSpec& a = world.agents[i];
    const int p = partner[i], t = a.target;
    if (p < -1 || p >= static_cast<int>(n) || p == static_cast<int>(i)) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) + " has partner " +
                                  std::to_string(p));
    }
    const bool interceptor = kind[i] == FlightKind::kInterceptor;
    if (t < -1 || t >= static_cast<int>(n) || t == static_cast<int>(i) || interceptor != (t >= 0)) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) + " has target " +
                                  std::to_string(t));
    }
    if (interceptor != (a.role == Role::kAdversary)) {
      throw std::invalid_argument("Fleet: drone " + std::to_string(i) +
                                  (interceptor ? " is an interceptor without role Adversary"
                                               : " has role Adversary but is no interceptor"));
    }
    if (a.depart_step < 0) throw std::invalid_argument("Fleet: negative depart_step");
    if (a.route.empty()) {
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
  for (int i = 0; i < n; ++i) last_departure_ = std::max(last_departure_, fleet_.departStep(i));
  active_.assign(n, 0);
  geofence_.assign(n, 0);
  ended_.assign(n, 0);
  held_.assign(n, 0);
  held_from_ = state_.pos;
}

void FleetSim::setHeld(int i, bool held) {
  held_[i] = held ? 1 : 0;
  held_from_[i] = state_.pos[i];
}

void FleetSim::place(int i, const Vec3& pos, const Vec3& heading) {
  state_.pos[i] = pos;
  state_.heading[i] = heading;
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
  r.flight_time_s = std::max(0, state_.step - a.depart_step) * dt;
  r.nominal_time_s = a.nominal_length / speed;
  metrics_.EndFlight(static_cast<std::size_t>(i), r);
}

void FleetSim::detect() {
  const int n = fleet_.size();
  airborne_ = 0;
  for (int i = 0; i < n; ++i) {
    active_[i] = state_.flying(i) ? 1 : 0;
    airborne_ += active_[i];
  }
  peak_airborne_ = std::max(peak_airborne_, airborne_);
  const auto detected = detector_.Detect(state_.pos, state_.vel, active_);
  // Merge the last step's collisions (both drones crashed, so no longer active) into the
  // encounters; every collision is also an NMAC, a LoS and a conflict (ConflictParams nesting).
  encounters_.clear();
  std::size_t k = 0;
  for (const Contact& c : state_.contacts) {
    while (k < detected.size() && std::tie(detected[k].i, detected[k].j) < std::tie(c.i, c.j)) {
      encounters_.push_back(detected[k++]);
    }
    PairEncounter e = EvaluatePair(fleet_.conflict, state_.pos[c.i], state_.vel[c.i],
                                   state_.pos[c.j], state_.vel[c.j]);
    e.i = c.i;
    e.j = c.j;
    e.flags = encounter_flag::kConflict | encounter_flag::kLoss | encounter_flag::kNmac |
              encounter_flag::kCollision;
    e.distance_m = c.distance_m;
    if (e.severity <= 0.0) e.severity = 1.0 - c.distance_m / fleet_.conflict.protected_radius_m;
    encounters_.push_back(e);
  }
  encounters_.insert(encounters_.end(), detected.begin() + static_cast<std::ptrdiff_t>(k),
                     detected.end());
  detected_step_ = state_.step;
}

void FleetSim::sense() {
  if (detected_step_ != state_.step) detect();
}

void FleetSim::advance(std::span<const int> actions, std::span<const Vec3> velocities) {
  const int n = fleet_.size();
  sense();
  before_.assign(state_.status.begin(), state_.status.end());
  hits_before_.assign(state_.geofence_hits.begin(), state_.geofence_hits.end());
  // Held drones sit the engine's step out (not in the air for it), then fly on at their pose.
  for (int i = 0; i < n; ++i) {
    if (held_[i] && before_[i] == AgentStatus::kFlying) state_.status[i] = AgentStatus::kScheduled;
  }
  step(fleet_.world, state_, actions, velocities);
  const double dt = fleet_.world.sim.dt;
  for (int i = 0; i < n; ++i) {
    if (!held_[i] || before_[i] != AgentStatus::kFlying) continue;
    state_.status[i] = AgentStatus::kFlying;
    state_.prev_pos[i] = held_from_[i];
    state_.vel[i] = (state_.pos[i] - held_from_[i]) / dt;
    held_from_[i] = state_.pos[i];
  }
  for (int i = 0; i < n; ++i) {
    geofence_[i] = 0;
    if (before_[i] != AgentStatus::kFlying) continue;
    const bool outside = fleet_.tube && !fleet_.tube->contains(state_.pos[i]);
    geofence_[i] = state_.geofence_hits[i] != hits_before_[i] || outside ? 1 : 0;
    if (state_.status[i] == AgentStatus::kCrashed) endFlight(i, false);
    if (state_.status[i] == AgentStatus::kLanded) endFlight(i, true);
  }
  // The metrics account the state at the end of every step.
  detect();
  filtered_.clear();
  for (const PairEncounter& e : encounters_) {
    if (fleet_.partner[e.i] == e.j && !e.collision()) continue;
    filtered_.push_back(e);
  }
  metrics_.Step(filtered_, fleet_.world.sim.dt, geofence_);
}

bool FleetSim::done() const {
  if (state_.step >= fleet_.max_steps) return true;
  if (state_.step < last_departure_) return false;
  for (int i = 0; i < fleet_.size(); ++i) {
    if (state_.flying(i) || state_.status[i] == AgentStatus::kScheduled) return false;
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
