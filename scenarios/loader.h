// Scenario file loader and validator: reads a Protobuf text-format scenario (.pbtxt, schema
// scenarios/scenario.proto), checks every value, and reports the first problem as one located
// message (see scenario_error.h and docs/scenario-errors.md for every error class).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "scenarios/scenario.pb.h"
#include "scenarios/scenario_error.h"

namespace utm::scenario {

/// Reads, parses and validates the scenario file `file` (at most kMaxTextFileBytes, see
/// text_diagnostics.h).
///
/// Relative paths inside the scenario (agent controller policy checkpoints, octomap_file) are
/// resolved against the folder of `file`, checked to name an existing regular file, and
/// returned rewritten to the resolved path (folder / path, lexically normalised; absolute paths
/// are only normalised), so callers never need the scenario's folder. Output paths (outputs.*)
/// are left as written (they are relative to the working directory).
///
/// Optional message fields that are absent (simulation, sensors, ...) stay absent; read their
/// fields through the generated accessors to get the schema defaults (the paper's values).
///
/// Throws ScenarioError (never anything else for bad input) when the file cannot be read, does
/// not parse, or fails a semantic check. Only the first error is reported: the one at the
/// earliest position in the file (missing fields are located at their enclosing message, or at
/// 1:1 for top-level fields).
Scenario loadScenario(const std::filesystem::path& file);

/// Parses and validates scenario text already in memory (tests, stdin).
///
/// `display_name` is the file name used in error messages; `base_dir` is the folder that
/// relative paths inside the scenario resolve against ("" means the working directory).
/// Same checks, rewriting and errors as loadScenario.
Scenario parseScenario(std::string_view text, const std::string& display_name,
                       const std::filesystem::path& base_dir);

}  // namespace utm::scenario
