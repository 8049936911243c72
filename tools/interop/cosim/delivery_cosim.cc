#include "tools/interop/cosim/delivery_cosim.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include "tools/interop/cosim/lockstep.h"
#include "utm/step.h"

namespace utm::cosim {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

const char* deliveryPhaseName(DeliveryPhase p) {
  switch (p) {
    case DeliveryPhase::kWaiting:
      return "waiting";
    case DeliveryPhase::kOutbound:
      return "outbound";
    case DeliveryPhase::kOnGround:
      return "on_ground";
    case DeliveryPhase::kReturning:
      return "returning";
    case DeliveryPhase::kRecovered:
      return "recovered";
    case DeliveryPhase::kFailed:
      return "failed";
  }
  return "unknown";
}

DeliveryCosim::DeliveryCosim(World world,
                             std::vector<std::unique_ptr<policy::Controller>> controllers,
                             std::vector<DeliverySpec> deliveries, GroundSim& ground,
                             std::uint64_t seed)
    : world_(std::move(world)),
      controllers_(std::move(controllers)),
      deliveries_(std::move(deliveries)),
      ground_(ground) {
  if (static_cast<int>(controllers_.size()) != world_.size()) {
    throw std::invalid_argument("co-simulation: " + std::to_string(controllers_.size()) +
                                " controllers for " + std::to_string(world_.size()) + " drones");
  }
  for (const auto& c : controllers_) {
    if (!c) throw std::invalid_argument("co-simulation: a drone has no controller");
  }
  std::set<int> used;
  for (const DeliverySpec& d : deliveries_) {
    if (d.drone < 0 || d.drone >= world_.size()) {
      throw std::invalid_argument("co-simulation: delivery drone index " + std::to_string(d.drone) +
                                  " out of range");
    }
    const AgentSpec& a = world_.agents[d.drone];
    if (a.role != Role::kFriend) {
      throw std::invalid_argument("co-simulation: delivery drone '" + a.id +
                                  "' must have role FRIEND (it lands at its goal)");
    }
    if (!used.insert(d.drone).second) {
      throw std::invalid_argument("co-simulation: drone '" + a.id + "' has two deliveries");
    }
    if (d.vehicle.empty()) {
      throw std::invalid_argument("co-simulation: delivery of '" + a.id + "' names no vehicle");
    }
    if (!(d.launch_time_s >= 0.0) || !std::isfinite(d.launch_time_s)) {
      throw std::invalid_argument("co-simulation: launch time of '" + a.id +
                                  "' must be >= 0 (got " + FormatSeconds(d.launch_time_s) + ")");
    }
    if (!(d.dwell_s >= 0.0) || !std::isfinite(d.dwell_s)) {
      throw std::invalid_argument("co-simulation: dwell of '" + a.id + "' must be >= 0 (got " +
                                  FormatSeconds(d.dwell_s) + ")");
    }
  }
  const std::uint64_t episode_seed = deriveSeed(seed, 0);
  state_ = resetState(world_, episode_seed);
  controller_rng_ = Rng(deriveSeed(episode_seed, 0xC0));
  actions_.assign(world_.size(), 0);
  for (const DeliverySpec& d : deliveries_) {
    state_.status[d.drone] = AgentStatus::kScheduled;
    state_.vel[d.drone] = Vec3::Zero();
  }
  phases_.assign(deliveries_.size(), DeliveryPhase::kWaiting);
  phase_since_.assign(deliveries_.size(), 0.0);
  vehicle_pos_.assign(deliveries_.size(), std::nullopt);
}

double DeliveryCosim::time() const { return time0_ + static_cast<double>(steps_) * world_.sim.dt; }

void DeliveryCosim::Start(StepObserver observer) {
  if (started_) throw std::logic_error("DeliveryCosim::Start called twice");
  started_ = true;
  observer_ = std::move(observer);
  CheckStepLength(ground_.DeltaT(), world_.sim.dt);
  time0_ = ground_.Time();
  const auto t0 = Clock::now();
  Exchange();
  LockstepRecord r;
  r.step = 0;
  r.utm_time = time();
  r.ground_time = ground_.Time();
  r.exchange_us = MicrosSince(t0);
  lockstep_.push_back(r);
  if (observer_) observer_(world_, state_, time());
}

void DeliveryCosim::Launch(int k, const Vec3& from, const Vec3& to, DeliveryPhase phase) {
  const int i = deliveries_[k].drone;
  AgentSpec& a = world_.agents[i];
  const Aabb& box = world_.airspace;
  const Vec3 start = from.cwiseMax(box.lo).cwiseMin(box.hi);
  const Vec3 goal = to.cwiseMax(box.lo).cwiseMin(box.hi);
  const double cruise = std::clamp(world_.sim.cruise_altitude, box.lo.z(), box.hi.z());
  // Straight delivery leg: vertical takeoff, level cruise, vertical landing.
  a.start = start;
  a.goal = goal;
  a.route = {Vec3(start.x(), start.y(), cruise), Vec3(goal.x(), goal.y(), cruise), goal};
  a.nominal_length = std::abs(cruise - start.z()) +
                     std::hypot(goal.x() - start.x(), goal.y() - start.y()) +
                     std::abs(cruise - goal.z());
  state_.pos[i] = start;
  state_.vel[i] = Vec3::Zero();
  state_.waypoint[i] = 0;
  const Vec3 d = goal - start;
  const double h = std::hypot(d.x(), d.y());
  if (h > 1e-9) state_.heading[i] = Vec3(d.x() / h, d.y() / h, 0.0);
  state_.status[i] = AgentStatus::kFlying;
  phases_[k] = phase;
  phase_since_[k] = time();
}

void DeliveryCosim::Exchange() {
  const double t = time();
  for (std::size_t k = 0; k < deliveries_.size(); ++k) {
    const DeliverySpec& d = deliveries_[k];
    const int i = d.drone;
    if (phases_[k] == DeliveryPhase::kRecovered || phases_[k] == DeliveryPhase::kFailed) continue;
    if (const auto p = ground_.VehiclePosition(d.vehicle)) vehicle_pos_[k] = p;
    const AgentStatus st = state_.status[i];
    switch (phases_[k]) {
      case DeliveryPhase::kWaiting:
        if (t + 1e-9 >= d.launch_time_s && vehicle_pos_[k]) {
          Launch(static_cast<int>(k), *vehicle_pos_[k], world_.agents[i].goal,
                 DeliveryPhase::kOutbound);
          launches_.push_back({world_.agents[i].id, d.vehicle, t, *vehicle_pos_[k], state_.pos[i]});
        }
        break;
      case DeliveryPhase::kOutbound:
        if (st == AgentStatus::kLanded) {
          if (d.recover) {
            phases_[k] = DeliveryPhase::kOnGround;
            phase_since_[k] = t;
          } else {
            phases_[k] = DeliveryPhase::kRecovered;
            recoveries_.push_back({world_.agents[i].id, d.vehicle, t, state_.pos[i],
                                   vehicle_pos_[k].value_or(Vec3::Zero())});
          }
        }
        break;
      case DeliveryPhase::kOnGround:
        if (t + 1e-9 >= phase_since_[k] + d.dwell_s && vehicle_pos_[k]) {
          Launch(static_cast<int>(k), state_.pos[i], *vehicle_pos_[k], DeliveryPhase::kReturning);
        }
        break;
      case DeliveryPhase::kReturning:
        if (st == AgentStatus::kLanded) {
          phases_[k] = DeliveryPhase::kRecovered;
          recoveries_.push_back({world_.agents[i].id, d.vehicle, t, state_.pos[i],
                                 vehicle_pos_[k].value_or(Vec3::Zero())});
        } else if (vehicle_pos_[k]) {
          // Follow the vehicle: the last two waypoints and the goal track its position.
          AgentSpec& a = world_.agents[i];
          const Vec3 g = vehicle_pos_[k]->cwiseMax(world_.airspace.lo).cwiseMin(world_.airspace.hi);
          a.goal = g;
          a.route[1] = Vec3(g.x(), g.y(), a.route[1].z());
          a.route[2] = g;
        }
        break;
      default:
        break;
    }
    if (state_.status[i] == AgentStatus::kCrashed || state_.status[i] == AgentStatus::kInactive) {
      phases_[k] = DeliveryPhase::kFailed;
    }
    const DeliveryPhase ph = phases_[k];
    if (ph == DeliveryPhase::kRecovered || ph == DeliveryPhase::kFailed) {
      ground_.HideDrone(world_.agents[i].id);
    } else if (ph != DeliveryPhase::kWaiting) {
      ground_.ShowDrone(world_.agents[i].id, state_.pos[i]);
    }
  }
}

void DeliveryCosim::Step() {
  if (!started_) throw std::logic_error("DeliveryCosim::Step before Start");
  LockstepRecord r;
  auto t0 = Clock::now();
  if (state_.outcome == EpisodeStatus::kRunning) {
    for (int i = 0; i < world_.size(); ++i) {
      actions_[i] = state_.flying(i) ? controllers_[i]->act(world_, state_, i, controller_rng_) : 0;
    }
    step(world_, state_, actions_);
  }
  ++steps_;
  r.utm_step_us = MicrosSince(t0);
  t0 = Clock::now();
  ground_.Step();
  r.ground_step_us = MicrosSince(t0);
  r.step = steps_;
  r.utm_time = time();
  r.ground_time = ground_.Time();
  CheckLockstep(steps_, r.utm_time, r.ground_time);
  t0 = Clock::now();
  Exchange();
  r.exchange_us = MicrosSince(t0);
  lockstep_.push_back(r);
  if (observer_) observer_(world_, state_, time());
}

}  // namespace utm::cosim
