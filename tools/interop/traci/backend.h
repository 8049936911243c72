// The simulation seen through TraCI. The server only talks to this interface; an adapter over
// the UTM simulator (or a test double) implements it. All calls come from the server thread.
// Drones appear as TraCI vehicles. Coordinates are the world frame [m] (x east, y north,
// z up), which the server reports unchanged as SUMO network coordinates.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "utm/geometry.h"

namespace utm::traci {

/// Snapshot of one vehicle (drone) as TraCI reports it.
struct VehicleState {
  Vec3 position = Vec3::Zero();  ///< world position [m]
  double speed = 0.0;            ///< speed magnitude [m/s], >= 0
  /// Heading in SUMO's convention [deg]: 0 = north (+y), 90 = east (+x), clockwise, [0, 360).
  double angle = 0.0;
  std::string type_id;   ///< vehicle type id (e.g. the drone model)
  std::string route_id;  ///< route / mission id
};

/// Abstract simulation the TraCI server drives.
class Backend {
 public:
  virtual ~Backend() = default;

  /// Current simulation time [s], >= 0; advances by DeltaT() per Step().
  virtual double Time() const = 0;
  /// Step length [s], > 0, constant during a run.
  virtual double DeltaT() const = 0;
  /// Advances the simulation by one step. Must not throw.
  virtual void Step() = 0;

  /// Ids of the vehicles currently in the simulation (departed, not arrived), stable order.
  virtual std::vector<std::string> VehicleIds() const = 0;
  /// State of vehicle `id`, or nullopt when no such vehicle is in the simulation.
  virtual std::optional<VehicleState> Vehicle(std::string_view id) const = 0;

  /// Ids of vehicles that were loaded (became known) in the last step.
  virtual std::vector<std::string> LoadedIds() const = 0;
  /// Ids of vehicles that departed (entered the simulation) in the last step.
  virtual std::vector<std::string> DepartedIds() const = 0;
  /// Ids of vehicles that arrived (left the simulation) in the last step.
  virtual std::vector<std::string> ArrivedIds() const = 0;
  /// Vehicles in the simulation plus those still waiting to depart, >= 0.
  virtual int MinExpectedNumber() const = 0;

  /// Places vehicle `id` at (x, y, z) [m]; z == nullopt keeps its altitude; angle == nullopt
  /// keeps (or lets the backend derive) the heading, else the SUMO heading [deg]. Control stays as
  /// it was: a policy-controlled drone continues from the new pose with its policy, an externally
  /// controlled one stays there until moved again. Returns false and sets *error when the
  /// vehicle is unknown or the pose is rejected (e.g. inside an obstacle or outside the world).
  virtual bool MoveToXY(std::string_view id, double x, double y, std::optional<double> z,
                        std::optional<double> angle, std::string* error) = 0;

  /// external == true hands vehicle `id` to the TraCI client: its policy stops moving it and
  /// it holds its pose between MoveToXY calls. false gives it back to its policy. Returns false
  /// and sets *error when the vehicle is unknown.
  virtual bool SetExternalControl(std::string_view id, bool external, std::string* error) = 0;
  /// True when vehicle `id` exists and is under external control.
  virtual bool IsExternallyControlled(std::string_view id) const = 0;

  // Optional capabilities (defaults work for any backend).

  /// vehicle.setSpeed: speed >= 0 [m/s] hands vehicle `id` to the client, which then flies at
  /// that speed along the vehicle's heading; speed < 0 (SUMO: -1) gives it back to its policy.
  /// Returns false and sets *error when the vehicle is unknown or the backend cannot do it
  /// (the default: not supported).
  virtual bool SetSpeed(std::string_view id, double speed, std::string* error);

  /// Ids of the vehicles within radius_m [m] (3-D distance <= radius_m, radius_m >= 0) of
  /// vehicle `id`, `id` itself included (as SUMO's context subscriptions include the ego
  /// vehicle), in VehicleIds() order; empty when `id` is not in the simulation. The default
  /// compares every vehicle (O(N) per call); large backends override it with a spatial index.
  virtual std::vector<std::string> VehiclesWithin(std::string_view id, double radius_m) const;
};

}  // namespace utm::traci
