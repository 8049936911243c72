// The checks of the `simulation` and `sensors` sections that three-agent and corridor files
// share (both schemas use scenario.proto's Simulation and Sensors messages).
#pragma once

#include "scenarios/scenario.pb.h"
#include "scenarios/text_diagnostics.h"

namespace utm::scenario {

/// Motion fields of `sim` (at path `at`): dt, move distance, collision and goal radii, evasion
/// range and the velocity envelope > 0; gusts >= 0. Findings go to `d`.
void checkMotion(Diagnostics& d, const Simulation& sim, const FieldPath& at);

/// Sensor fields of `sensors` (at path `at`): camera and LiDAR ranges and TTC cap > 0, GPS
/// noise >= 0, camera dropout in [0, 1).
void checkSensors(Diagnostics& d, const Sensors& sensors, const FieldPath& at);

}  // namespace utm::scenario
