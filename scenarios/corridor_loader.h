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
/// for bad input) when the file cannot be read, does not parse or fails a check: volume missing
/// or empty; altitude band outside the volume or inverted; fewer than two vertiports, duplicate
/// or missing ids, pads outside the volume or inside an obstacle; no demand, non-positive counts
/// or rates; negative mix shares or all shares zero, rates or fractions out of range; separation
/// thresholds not nested (see utm::ConflictParams::Validate); non-positive simulation values.
CorridorScenario loadCorridor(const std::filesystem::path& file);

/// Same checks on text in memory; `display_name` is the file name used in messages.
CorridorScenario parseCorridor(std::string_view text, const std::string& display_name);

}  // namespace utm::scenario
