// The checks of the `simulation` and `sensors` sections that three-agent and corridor files
// share (both schemas use scenario.proto's Simulation and Sensors messages).
#pragma once

#include <utility>
#include <vector>

#include "scenarios/scenario.pb.h"
#include "scenarios/text_diagnostics.h"
#include "utm/geometry.h"

namespace utm::scenario {

/// Motion fields of `sim` (at path `at`): dt, move distance, collision and goal radii, evasion
/// range and the velocity envelope > 0; dt in [kMinDt, kMaxDt], move distance >= kMinMoveDelta
/// (input_limits.h); gusts >= 0. Findings go to `d`.
void checkMotion(Diagnostics& d, const Simulation& sim, const FieldPath& at);

/// Sensor fields of `sensors` (at path `at`): camera and LiDAR ranges and TTC cap > 0, GPS
/// noise >= 0, camera dropout in [0, 1).
void checkSensors(Diagnostics& d, const Sensors& sensors, const FieldPath& at);

/// Planning fields of `planning` (at path `at`): clearance margin > 0, max_evaluations in
/// [1, kMaxEvaluations], octree_resolution_m in [kMinResolution, kMaxResolution].
void checkPlanningSection(Diagnostics& d, const Planning& planning, const FieldPath& at);

/// The clearance map a World or fleet will build from `obstacles` (the valid ones, each with its
/// index in the file's `obstacle` list) in `airspace` at planning.octree_resolution_m (skipped
/// when the resolution is out of range): the airspace must fit OctoMap's key range (else a
/// finding at planning.octree_resolution_m when it is set, at `airspace_at` otherwise), and the
/// map must fit utm::ClearanceMapEstimate's memory and grid limits (else a finding at the
/// obstacle after which the running estimate exceeds them). `root` is the file's root path.
void checkClearanceMap(Diagnostics& d, const Planning& planning, const FieldPath& root,
                       const utm::Aabb& airspace, const FieldPath& airspace_at,
                       const std::vector<std::pair<int, utm::Obstacle>>& obstacles);

}  // namespace utm::scenario
