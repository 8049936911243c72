#include "tools/interop/traci/sim_backend.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "tools/interop/traci/pose_check.h"
#include "utm/fcd_writer.h"
#include "utm/step.h"

namespace utm::traci {

SimBackend::SimBackend(World world, std::vector<std::unique_ptr<policy::Controller>> controllers,
                       std::uint64_t seed)
    : world_(std::move(world)), controllers_(std::move(controllers)) {
  if (static_cast<int>(controllers_.size()) != world_.size()) {
    throw std::invalid_argument("SimBackend: " + std::to_string(controllers_.size()) +
                                " controllers for " + std::to_string(world_.size()) + " drones");
  }
  for (int i = 0; i < world_.size(); ++i) {
    if (!controllers_[i]) {
      throw std::invalid_argument("SimBackend: no controller for drone '" + world_.agents[i].id +
                                  "'");
    }
    index_.emplace(world_.agents[i].id, i);
  }
  // Episode 0 of `utm run --seed seed`: the same reset seed and controller stream as
  // policy::runEpisode(world, controllers, deriveSeed(seed, 0)).
  const std::uint64_t episode_seed = deriveSeed(seed, 0);
  state_ = resetState(world_, episode_seed);
  controller_rng_ = Rng(deriveSeed(episode_seed, 0xC0));
  actions_.assign(world_.size(), 0);
  external_.assign(world_.size(), 0);
  set_speed_.assign(world_.size(), -1.0);
  present_.assign(world_.size(), 0);
  for (int i = 0; i < world_.size(); ++i) present_[i] = state_.flying(i) ? 1 : 0;
  last_pos_ = state_.pos;
}

void SimBackend::SetStepObserver(StepObserver observer) {
  observer_ = std::move(observer);
  if (observer_) observer_(world_, state_, Time());
}

int SimBackend::IndexOf(std::string_view id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

double SimBackend::Time() const { return static_cast<double>(steps_) * world_.sim.dt; }

double SimBackend::DeltaT() const { return world_.sim.dt; }

bool SimBackend::InSimulation(int i) const {
  return state_.outcome == EpisodeStatus::kRunning && state_.flying(i);
}

void SimBackend::CheckExternalCollisions() {
  const int h = world_.hero;
  if (h < 0 || !state_.flying(h) || state_.outcome != EpisodeStatus::kRunning) return;
  for (int j = 0; j < world_.size(); ++j) {
    if (j == h || !state_.flying(j) || !(Held(h) || Held(j))) continue;
    const Role role = world_.agents[j].role;
    const double d = (state_.pos[j] - state_.pos[h]).norm();
    if (role == Role::kAdversary) state_.min_sep_adversary = std::min(state_.min_sep_adversary, d);
    if (role == Role::kFriend) state_.min_sep_friend = std::min(state_.min_sep_friend, d);
    if (d < world_.sim.collision_radius) {
      state_.outcome = EpisodeStatus::kCollision;
      state_.collision =
          role == Role::kAdversary ? CollisionKind::kAdversary : CollisionKind::kFriend;
      state_.collision_step = state_.step;
      state_.status[h] = AgentStatus::kCrashed;
      state_.status[j] = AgentStatus::kCrashed;
      return;
    }
  }
}

void SimBackend::Step() {
  loaded_.clear();
  departed_.clear();
  arrived_.clear();
  if (first_step_) {
    // Drones in the air at reset (and those scheduled for later) become known with the first
    // step, as SUMO reports vehicles departing at time 0 after its first step.
    for (int i = 0; i < world_.size(); ++i) {
      if (present_[i] || state_.status[i] == AgentStatus::kScheduled) {
        loaded_.push_back(world_.agents[i].id);
      }
      if (present_[i]) departed_.push_back(world_.agents[i].id);
    }
    first_step_ = false;
  }
  const bool running = state_.outcome == EpisodeStatus::kRunning;
  if (running) {
    const int n = world_.size();
    for (int i = 0; i < n; ++i) {
      if (set_speed_[i] < 0.0 || !state_.flying(i)) continue;
      const Vec3 next = state_.pos[i] + state_.heading[i] * (set_speed_[i] * world_.sim.dt);
      if (CheckPose(world_, "", next, nullptr)) state_.pos[i] = next;
    }
    for (int i = 0; i < n; ++i) {
      actions_[i] = state_.flying(i) && !Held(i)
                        ? controllers_[i]->act(world_, state_, i, controller_rng_)
                        : 0;
    }
    // Externally controlled drones are out of the simulator's step (they hold their pose).
    for (int i = 0; i < n; ++i) {
      if (Held(i) && state_.flying(i)) state_.status[i] = AgentStatus::kScheduled;
    }
    step(world_, state_, actions_);
    for (int i = 0; i < n; ++i) {
      if (!Held(i)) continue;
      if (state_.status[i] == AgentStatus::kScheduled) state_.status[i] = AgentStatus::kFlying;
      state_.vel[i] = (state_.pos[i] - last_pos_[i]) / world_.sim.dt;
    }
    CheckExternalCollisions();
    last_pos_ = state_.pos;
  }
  ++steps_;
  for (int i = 0; i < world_.size(); ++i) {
    const bool now = InSimulation(i);
    if (present_[i] && !now) arrived_.push_back(world_.agents[i].id);
    if (!present_[i] && now) departed_.push_back(world_.agents[i].id);
    present_[i] = now ? 1 : 0;
  }
  if (running && observer_) observer_(world_, state_, Time());
}

std::vector<std::string> SimBackend::VehicleIds() const {
  std::vector<std::string> ids;
  for (int i = 0; i < world_.size(); ++i) {
    if (present_[i]) ids.push_back(world_.agents[i].id);
  }
  return ids;
}

std::optional<VehicleState> SimBackend::Vehicle(std::string_view id) const {
  const int i = IndexOf(id);
  if (i < 0 || !present_[i]) return std::nullopt;
  VehicleState v;
  v.position = state_.pos[i];
  v.speed = state_.vel[i].norm();
  v.angle = sumoAngle(state_.heading[i]);
  v.type_id = roleName(world_.agents[i].role);
  v.route_id = world_.agents[i].id + "_route";
  return v;
}

int SimBackend::MinExpectedNumber() const {
  if (state_.outcome != EpisodeStatus::kRunning) return 0;
  int n = 0;
  for (int i = 0; i < world_.size(); ++i) {
    if (present_[i] || state_.status[i] == AgentStatus::kScheduled) ++n;
  }
  return n;
}

bool SimBackend::MoveToXY(std::string_view id, double x, double y, std::optional<double> z,
                          std::optional<double> angle, std::string* error) {
  const int i = IndexOf(id);
  if (i < 0 || !present_[i]) {
    if (error) *error = "Vehicle '" + std::string(id) + "' is not known.";
    return false;
  }
  const Vec3 p(x, y, z.value_or(state_.pos[i].z()));
  if (!CheckPose(world_, id, p, error)) return false;
  if (angle && std::isfinite(*angle)) state_.heading[i] = HeadingOfSumoAngle(*angle);
  state_.pos[i] = p;
  return true;
}

bool SimBackend::SetExternalControl(std::string_view id, bool external, std::string* error) {
  const int i = IndexOf(id);
  if (i < 0 || !present_[i]) {
    if (error) *error = "Vehicle '" + std::string(id) + "' is not known.";
    return false;
  }
  external_[i] = external ? 1 : 0;
  last_pos_[i] = state_.pos[i];
  return true;
}

bool SimBackend::IsExternallyControlled(std::string_view id) const {
  const int i = IndexOf(id);
  return i >= 0 && present_[i] && Held(i);
}

bool SimBackend::SetSpeed(std::string_view id, double speed, std::string* error) {
  const int i = IndexOf(id);
  if (i < 0 || !present_[i]) {
    if (error) *error = "Vehicle '" + std::string(id) + "' is not known.";
    return false;
  }
  if (!Held(i)) last_pos_[i] = state_.pos[i];
  set_speed_[i] = speed >= 0.0 ? speed : -1.0;
  return true;
}

}  // namespace utm::traci
