#include "tools/interop/traci/fleet_backend.h"

#include <algorithm>
#include <cmath>

#include "tools/interop/traci/pose_check.h"
#include "utm/fcd_writer.h"

namespace utm::traci {
namespace {

/// Smallest cell of the neighbour grid [m]; larger ranges use range / kMaxReachCells.
constexpr double kMinGridCell = 25.0;

std::unique_ptr<policy::Actor> copyOf(const policy::Actor* a) {
  return a ? std::make_unique<policy::Actor>(*a) : nullptr;
}

}  // namespace

FleetBackend::FleetBackend(const Fleet& fleet, const FleetBackendOptions& options)
    : fleet_(std::make_unique<Fleet>(policy::configureFleet(fleet, options.mode))) {
  sim_ = std::make_unique<FleetSim>(*fleet_, options.seed);
  controller_ = std::make_unique<policy::FleetController>(
      *fleet_, options.mode, copyOf(options.hero), policy::MvpOptions{}, options.interceptors,
      copyOf(options.adversary));
  const int n = fleet_->size();
  actions_.assign(n, 0);
  velocities_.assign(n, Vec3::Zero());
  external_.assign(n, 0);
  set_speed_.assign(n, -1.0);
  present_.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    index_.emplace(fleet_->world.agents[i].id, i);
    present_[i] = sim_->state().flying(i) ? 1 : 0;
  }
}

int FleetBackend::IndexOf(std::string_view id) const {
  const auto it = index_.find(id);
  return it == index_.end() ? -1 : it->second;
}

int FleetBackend::Present(std::string_view id, std::string* error) const {
  const int i = IndexOf(id);
  if (i >= 0 && present_[i]) return i;
  if (error) *error = "Vehicle '" + std::string(id) + "' is not known.";
  return -1;
}

double FleetBackend::Time() const { return static_cast<double>(steps_) * DeltaT(); }

double FleetBackend::DeltaT() const { return fleet_->world.sim.dt; }

void FleetBackend::FlySpeedControlled() {
  const SimState& s = sim_->state();
  for (int i = 0; i < fleet_->size(); ++i) {
    if (set_speed_[i] < 0.0 || !s.flying(i)) continue;
    const Vec3 next = s.pos[i] + s.heading[i] * (set_speed_[i] * DeltaT());
    if (CheckPose(fleet_->world, "", next, nullptr)) sim_->place(i, next, s.heading[i]);
  }
}

void FleetBackend::Step() {
  loaded_.clear();
  departed_.clear();
  arrived_.clear();
  const int n = fleet_->size();
  if (steps_ == 0) {
    // Every drone becomes known with the first step; those flying at time 0 depart with it, as
    // SUMO reports vehicles departing at time 0 after its first step.
    for (int i = 0; i < n; ++i) {
      loaded_.push_back(fleet_->world.agents[i].id);
      if (present_[i]) departed_.push_back(fleet_->world.agents[i].id);
    }
  }
  if (!over_) {
    FlySpeedControlled();
    sim_->sense();
    controller_->decide(*sim_, actions_, velocities_);
    sim_->advance(actions_, velocities_);
    over_ = sim_->done();
  }
  ++steps_;
  for (int i = 0; i < n; ++i) {
    const bool now = !over_ && sim_->state().flying(i);
    if (present_[i] && !now) arrived_.push_back(fleet_->world.agents[i].id);
    if (!present_[i] && now) departed_.push_back(fleet_->world.agents[i].id);
    present_[i] = now ? 1 : 0;
    if (!now) {
      external_[i] = 0;
      set_speed_[i] = -1.0;
    }
  }
}

std::vector<std::string> FleetBackend::VehicleIds() const {
  std::vector<std::string> ids;
  for (int i = 0; i < fleet_->size(); ++i) {
    if (present_[i]) ids.push_back(fleet_->world.agents[i].id);
  }
  return ids;
}

std::optional<VehicleState> FleetBackend::Vehicle(std::string_view id) const {
  const int i = Present(id, nullptr);
  if (i < 0) return std::nullopt;
  const SimState& s = sim_->state();
  VehicleState v;
  v.position = s.pos[i];
  v.speed = s.vel[i].norm();
  v.angle = sumoAngle(s.heading[i]);
  v.type_id = flightKindName(fleet_->kind[i]);
  v.route_id = fleet_->world.agents[i].id + "_route";
  return v;
}

int FleetBackend::MinExpectedNumber() const {
  if (over_) return 0;
  int n = 0;
  for (int i = 0; i < fleet_->size(); ++i) {
    if (present_[i] || sim_->state().status[i] == AgentStatus::kScheduled) ++n;
  }
  return n;
}

void FleetBackend::UpdateHold(int i) {
  const bool hold = external_[i] || set_speed_[i] >= 0.0;
  if (hold != sim_->held(i)) sim_->setHeld(i, hold);
}

bool FleetBackend::MoveToXY(std::string_view id, double x, double y, std::optional<double> z,
                            std::optional<double> angle, std::string* error) {
  const int i = Present(id, error);
  if (i < 0) return false;
  const SimState& s = sim_->state();
  const Vec3 p(x, y, z.value_or(s.pos[i].z()));
  if (!CheckPose(fleet_->world, id, p, error)) return false;
  const Vec3 heading = angle && std::isfinite(*angle) ? HeadingOfSumoAngle(*angle) : s.heading[i];
  sim_->place(i, p, heading);
  grid_step_ = -1;  // positions changed within the step
  return true;
}

bool FleetBackend::SetExternalControl(std::string_view id, bool external, std::string* error) {
  const int i = Present(id, error);
  if (i < 0) return false;
  external_[i] = external ? 1 : 0;
  UpdateHold(i);
  return true;
}

bool FleetBackend::IsExternallyControlled(std::string_view id) const {
  const int i = Present(id, nullptr);
  return i >= 0 && sim_->held(i);
}

bool FleetBackend::SetSpeed(std::string_view id, double speed, std::string* error) {
  const int i = Present(id, error);
  if (i < 0) return false;
  set_speed_[i] = speed >= 0.0 ? speed : -1.0;
  UpdateHold(i);
  return true;
}

std::vector<std::string> FleetBackend::VehiclesWithin(std::string_view id, double radius_m) const {
  std::vector<std::string> out;
  const int ego = Present(id, nullptr);
  if (ego < 0) return out;
  const double cell = std::max(kMinGridCell, radius_m / SpatialGrid::kMaxReachCells);
  if (grid_step_ != steps_ || grid_cell_ != cell) {
    grid_.Build(sim_->state().pos, present_, cell);
    grid_step_ = steps_;
    grid_cell_ = cell;
  }
  grid_.FindNeighbours(sim_->state().pos[ego], radius_m, &near_);
  out.reserve(near_.size());
  for (const std::int32_t j : near_) out.push_back(fleet_->world.agents[j].id);
  return out;
}

}  // namespace utm::traci
