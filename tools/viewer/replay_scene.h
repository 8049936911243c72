// The scene of a replay from the scenario file the run flew: the airspace and buildings of a
// three-agent scenario, or of a corridor (also its tube, its separation zones, and the flight
// kinds of the fleet the file generates at its own seed and demand, matched by vehicle id).
#pragma once

#include <string>

#include "tools/viewer/replay.h"

namespace utm::viewer {

/// Loads `path` (a three-agent or corridor scenario file, told apart by its fields) and sets
/// r.airspace, r.obstacles, r.tube and r.zones; for a corridor also the kind and formation
/// partner of every drone whose id is a flight of the file's fleet (cooperative,
/// noncooperative, interceptor); for a three-agent file the Hero and Friend as partners. Throws
/// scenario::ScenarioError (located where the loaders locate it) for bad files.
void attachScene(Replay& r, const std::string& path);

}  // namespace utm::viewer
