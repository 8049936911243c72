// The TraCI backend of a corridor fleet: a utm::FleetSim flown by a policy::FleetController
// (learned Hero policy, MVP or no avoidance; interceptors by policy or pursuit), seen through
// utm::traci::Backend, so `utm serve CORRIDOR.pbtxt` hands hundreds to thousands of drones to
// SUMO's clients.
//
// One Backend::Step() is one fleet step: sense(), decide(), advance() (the steps `utm sweep`
// runs), so with no client interference the drones fly exactly the run policy::runFleet flies
// for the same fleet, mode and seed.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "policy/actor.h"
#include "policy/fleet_controller.h"
#include "tools/interop/traci/backend.h"
#include "utm/fleet_step.h"
#include "utm/spatial_grid.h"

namespace utm::traci {

/// How the fleet is flown.
struct FleetBackendOptions {
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;  ///< cooperative drones
  /// Hero policy, required for AvoidanceMode::kHero (copied).
  const policy::Actor* hero = nullptr;
  policy::InterceptorMode interceptors = policy::InterceptorMode::kPursuit;
  /// Adversary policy, required for InterceptorMode::kPolicy (copied).
  const policy::Actor* adversary = nullptr;
  std::uint64_t seed = 0;  ///< FleetSim seed (GPS noise), as policy::runFleet's `seed`
};

/// Backend over one fleet run.
///
/// Vehicles: every flying drone (AgentStatus::kFlying) is a TraCI vehicle with id AgentSpec::id,
/// type id = its kind (flightKindName: cooperative, noncooperative, interceptor), route id
/// "<id>_route", vehicle class custom1. Every drone is loaded by the first Step(); a drone is
/// departed by the step that makes it fly (those flying at time 0 by the first Step()) and
/// arrived by the step that lands, crashes or deactivates it, or by the step at which the run is
/// over (FleetSim::done(): Fleet::max_steps, or everything has flown). Afterwards time keeps
/// advancing with an empty simulation and MinExpectedNumber() is 0; before, it is flying +
/// scheduled drones.
///
/// Hand-over: SetExternalControl(true) holds the drone (FleetSim::setHeld: outside the engine's
/// step, no swept collisions, no route progress; the conflict detector still sees it): it stays
/// where MoveToXY puts it. MoveToXY alone keeps the control as it was (a drone flown by its
/// controller continues from the new pose). SetSpeed(v >= 0) also holds it and moves it v * dt
/// per step along its heading (stopping at the airspace boundary or in front of an obstacle);
/// SetSpeed(< 0) ends the speed control, and the drone returns to its controller unless it is
/// also externally controlled. Its speed is its displacement over the last step / dt.
class FleetBackend final : public Backend {
 public:
  /// Copies the fleet (validated: throws std::invalid_argument as Fleet::validate and
  /// policy::FleetController do, e.g. kHero without a Hero policy). The fleet is flown as
  /// policy::configureFleet(fleet, options.mode).
  FleetBackend(const Fleet& fleet, const FleetBackendOptions& options);

  const Fleet& fleet() const { return *fleet_; }
  const FleetSim& sim() const { return *sim_; }
  /// Index of drone `id` in the fleet, or -1.
  int IndexOf(std::string_view id) const;

  // Backend
  double Time() const override;
  double DeltaT() const override;
  void Step() override;
  std::vector<std::string> VehicleIds() const override;
  std::optional<VehicleState> Vehicle(std::string_view id) const override;
  std::vector<std::string> LoadedIds() const override { return loaded_; }
  std::vector<std::string> DepartedIds() const override { return departed_; }
  std::vector<std::string> ArrivedIds() const override { return arrived_; }
  int MinExpectedNumber() const override;
  bool MoveToXY(std::string_view id, double x, double y, std::optional<double> z,
                std::optional<double> angle, std::string* error) override;
  bool SetExternalControl(std::string_view id, bool external, std::string* error) override;
  bool IsExternallyControlled(std::string_view id) const override;
  bool SetSpeed(std::string_view id, double speed, std::string* error) override;
  std::vector<std::string> VehiclesWithin(std::string_view id, double radius_m) const override;

 private:
  /// Index of a drone in the simulation, else -1 with *error set.
  int Present(std::string_view id, std::string* error) const;
  bool FreePose(const Vec3& p) const;
  void UpdateHold(int i);
  void FlySpeedControlled();

  std::unique_ptr<Fleet> fleet_;  // stable address: FleetSim and FleetController refer to it
  std::unique_ptr<FleetSim> sim_;
  std::unique_ptr<policy::FleetController> controller_;
  std::vector<int> actions_;
  std::vector<Vec3> velocities_;
  std::vector<std::uint8_t> external_;  ///< SetExternalControl / MoveToXY
  std::vector<double> set_speed_;       ///< SetSpeed [m/s]; < 0 when not speed-controlled
  std::vector<std::uint8_t> present_;   ///< counted as a TraCI vehicle after the last step
  std::map<std::string, int, std::less<>> index_;
  std::int64_t steps_ = 0;
  bool over_ = false;
  std::vector<std::string> loaded_, departed_, arrived_;
  // Neighbour index over the present vehicles, built lazily once per step and cell size.
  mutable SpatialGrid grid_;
  mutable std::int64_t grid_step_ = -1;
  mutable double grid_cell_ = 0.0;
  mutable std::vector<std::int32_t> near_;
};

}  // namespace utm::traci
