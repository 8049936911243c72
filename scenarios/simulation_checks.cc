#include "scenarios/simulation_checks.h"

#include <fmt/format.h>

#include "scenarios/input_limits.h"
#include "utm/clearance_map.h"

namespace utm::scenario {

void checkMotion(Diagnostics& d, const Simulation& sim, const FieldPath& at) {
  for (const char* name :
       {"dt_s", "move_delta_m", "collision_radius_m", "goal_radius_m", "evasion_range_m",
        "max_speed_mps", "max_climb_rate_mps", "max_accel_mps2"}) {
    d.positive(sim, at, name);
  }
  if (sim.dt_s() > 0.0) {
    d.within(sim, at, "dt_s", kMinDt, kMaxDt, "FCD times have 2 decimals; input_limits.h");
  }
  if (sim.move_delta_m() > 0.0 && sim.move_delta_m() < kMinMoveDelta) {
    d.fail(at("move_delta_m"), formatNumber(sim.move_delta_m()),
           "must be >= " + formatNumber(kMinMoveDelta) + " (input_limits.h)");
  }
  d.nonNegative(sim, at, "gust_sigma_m");
}

void checkPlanningSection(Diagnostics& d, const Planning& planning, const FieldPath& at) {
  d.positive(planning, at, "clearance_margin_m");
  d.atLeast(planning, at, "max_evaluations", 1);
  d.atMost(planning, at, "max_evaluations", kMaxEvaluations, "input_limits.h");
  d.positive(planning, at, "octree_resolution_m");
  if (planning.octree_resolution_m() > 0.0) {
    d.within(planning, at, "octree_resolution_m", kMinResolution, kMaxResolution,
             "the clearance map's voxel edge; input_limits.h");
  }
}

void checkClearanceMap(Diagnostics& d, const Planning& planning, const FieldPath& root,
                       const utm::Aabb& airspace, const FieldPath& airspace_at,
                       const std::vector<std::pair<int, utm::Obstacle>>& obstacles) {
  const double res = planning.octree_resolution_m();
  if (!(res >= kMinResolution && res <= kMaxResolution)) return;
  const double key_limit = utm::ClearanceMapEstimate::kKeyRangeVoxels * res;
  if ((airspace.lo.array().abs() >= key_limit).any() ||
      (airspace.hi.array().abs() >= key_limit).any()) {
    const bool set = planning.has_octree_resolution_m();
    const FieldPath at = set ? root("planning")("octree_resolution_m") : airspace_at;
    d.fail(at, set ? formatNumber(res) : formatBox(airspace),
           "the airspace " + formatBox(airspace) + " exceeds the clearance map's range +-" +
               formatNumber(key_limit) + " m at planning.octree_resolution_m = " +
               formatNumber(res) + " m (32766 voxels from the origin; use a coarser resolution)");
    return;
  }
  std::vector<utm::Obstacle> shapes;
  shapes.reserve(obstacles.size());
  for (const auto& entry : obstacles) shapes.push_back(entry.second);
  const utm::ClearanceMapEstimate e = utm::ClearanceMap::estimate(airspace, shapes, res);
  if (e.first_over < 0) return;
  shapes.resize(static_cast<std::size_t>(e.first_over) + 1);
  const utm::ClearanceMapEstimate upto = utm::ClearanceMap::estimate(airspace, shapes, res);
  const double mib = 1024.0 * 1024.0;
  d.complain(root("obstacle", obstacles[e.first_over].first),
             fmt::format("the clearance map would hold {:.0f} voxels up to this obstacle at "
                         "planning.octree_resolution_m = {} m (about {:.0f} MiB, distance grid "
                         "{:.0f} voxels; limits {:.0f} MiB and {:.0f} grid voxels); use a coarser "
                         "resolution",
                         upto.voxels, formatNumber(res), upto.bytes / mib, upto.grid_cells,
                         utm::ClearanceMapEstimate::kMaxBytes / mib,
                         utm::ClearanceMapEstimate::kMaxGridCells));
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
