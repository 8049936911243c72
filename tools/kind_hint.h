// Which `utm` command takes which kind of scenario file (scenarios/file_kind.h), for the one
// message a command prints when it is given a file of another kind.
#pragma once

#include <string>
#include <string_view>

#include "scenarios/file_kind.h"
#include "scenarios/scenario_error.h"

namespace utm::tools {

/// The commands that take files of `kind`, for messages: "`utm run` or `utm serve`" (three-agent),
/// "`utm serve`, `utm cosim`, `utm sweep` (or
/// `utm regress` on its folder)" (corridor), "`utm cosim`" (co-simulation).
std::string_view commandsFor(scenario::FileKind kind);

/// The one-line message of a failed load: e.what(), and for a scenario::FileKindError the
/// commands that take the file's kind, e.g. `c.pbtxt:2:1: error: volume: a field of a corridor
/// scenario, so this file is a corridor scenario, not a three-agent scenario; use `utm serve`,
/// `utm cosim`, `utm sweep` (or `utm regress` on its folder) for a corridor scenario`.
std::string loadErrorMessage(const scenario::ScenarioError& e);

}  // namespace utm::tools
