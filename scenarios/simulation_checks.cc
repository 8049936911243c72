#include "scenarios/simulation_checks.h"

namespace utm::scenario {

void checkMotion(Diagnostics& d, const Simulation& sim, const FieldPath& at) {
  for (const char* name : {"dt_s", "move_delta_m", "collision_radius_m", "goal_radius_m",
                           "evasion_range_m", "max_speed_mps", "max_climb_rate_mps",
                           "max_accel_mps2"}) {
    d.positive(sim, at, name);
  }
  d.nonNegative(sim, at, "gust_sigma_m");
}

void checkSensors(Diagnostics& d, const Sensors& sensors, const FieldPath& at) {
  d.positive(sensors, at, "camera_range_m");
  d.positive(sensors, at, "lidar_range_m");
  d.nonNegative(sensors, at, "gps_noise_sigma_m");
  d.positive(sensors, at, "ttc_cap_s");
  d.checkDouble(
      sensors, at, "camera_dropout", [](double v) { return v >= 0.0 && v < 1.0; },
      "must be in [0, 1)");
}

}  // namespace utm::scenario
