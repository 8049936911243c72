// The ground-traffic side of a co-simulation, as the lockstep runner sees it: a simulation
// that advances in steps and reports where its vehicles are, and can show drones as points of
// interest. SumoLink (libtraci) implements it over a real SUMO; tests use a scripted double.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "utm/geometry.h"

namespace utm::cosim {

/// Abstract ground simulation (SUMO coordinates = the UTM world frame [m], x east, y north).
class GroundSim {
 public:
  virtual ~GroundSim() = default;

  /// Current simulation time [s], >= 0.
  virtual double Time() = 0;
  /// Step length [s], > 0.
  virtual double DeltaT() = 0;
  /// Advances one step. Throws std::runtime_error when the simulation is gone.
  virtual void Step() = 0;
  /// Position [m] of vehicle `id` (z from the network geometry, 0 on flat networks), or
  /// nullopt when the vehicle is not (or no longer) in the simulation.
  virtual std::optional<Vec3> VehiclePosition(const std::string& id) = 0;

  /// Shows drone `id` at `p` [m] (x, y as position; z as the "altitude" parameter [m]); adds
  /// the point of interest on the first call.
  virtual void ShowDrone(const std::string& id, const Vec3& p) = 0;
  /// Removes the point of interest of drone `id` if it is shown.
  virtual void HideDrone(const std::string& id) = 0;
};

}  // namespace utm::cosim
