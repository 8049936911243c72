// Corridor scenario loader and validator: reads a Protobuf text-format corridor file (schema
// scenarios/corridor.proto), checks every value and reports the earliest problem as one located
// ScenarioError (`FILE:LINE:COL: error: FIELD = VALUE: WHAT`, the style of scenarios/loader.h).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "scenarios/corridor.pb.h"
#include "scenarios/scenario_error.h"

namespace utm::scenario {

/// Reads, parses and validates the corridor file `file`. Throws ScenarioError (and nothing else
/// for bad input) when the file cannot be read, does not parse (this includes giving both a
/// `volume` and a `tube`) or fails a check: no volume and no tube, or an empty volume; a tube
/// with fewer than 2 centreline points, missing or non-finite coordinates, two equal consecutive
/// points, a missing or non-positive width or headroom, or a centreline segment closer than
/// planning.clearance_margin_m to an obstacle at a cruise level; altitude band outside the
/// volume / tube z range or inverted; fewer than two vertiports, duplicate or missing ids, pads
/// outside the volume (tube: pad disc not inside the tube) or inside an obstacle; no demand,
/// non-positive counts or rates; negative mix shares or all shares zero, rates or fractions out of
/// range; separation thresholds not nested (see utm::ConflictParams::Validate); non-positive
/// simulation values.
CorridorScenario loadCorridor(const std::filesystem::path& file);

/// Same checks on text in memory; `display_name` is the file name used in messages.
CorridorScenario parseCorridor(std::string_view text, const std::string& display_name);

}  // namespace utm::scenario
