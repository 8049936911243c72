// The "format_version" member of the project's JSON files (regression goldens, sweep.json):
// absent means the current version; a version newer than the reader's is refused with one
// located message in the compiler style of the scenario loaders:
//   FILE:LINE:COL: error: format_version 2 is newer than this utm supports (1)
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace utm::experiments {

/// What is wrong with a JSON file's format_version, and where.
struct FormatVersionProblem {
  int line = 0;        ///< 1-based line of the member's value; 0 when it cannot be located
  int column = 0;      ///< 1-based column (bytes) of the value; 0 with line 0
  std::string detail;  ///< e.g. "format_version 2 is newer than this utm supports (1)"
};

/// The check of checkJsonFormatVersion without the throw: nullopt when `doc`'s format_version
/// is absent or in [1, supported], otherwise the problem (for readers with their own error
/// type).
std::optional<FormatVersionProblem> findFormatVersionProblem(const nlohmann::json& doc,
                                                             std::string_view text, int supported);

/// Checks the top-level member "format_version" of `doc`, the JSON object parsed from `text`
/// (the file's whole text; used only to locate the member) of file `file`: absent, or an
/// integer in [1, supported]. Throws std::runtime_error with a `FILE:LINE:COL: error: ...`
/// message (1-based, at the member's value; `FILE: error: ...` when it cannot be located) for a
/// non-integer, a version < 1 or a version > `supported`.
void checkJsonFormatVersion(const nlohmann::json& doc, std::string_view text,
                            const std::string& file, int supported);

}  // namespace utm::experiments
