// The one exception type the scenario loader throws: a located, one-line diagnostic in the
// compiler style `FILE:LINE:COL: error: MESSAGE`.
#pragma once

#include <stdexcept>
#include <string>

namespace utm::scenario {

/// A scenario file could not be read, parsed or validated.
///
/// what() is the full one-line message:
///   - `FILE:LINE:COL: error: DETAIL` when the location is known (line >= 1),
///   - `FILE: error: DETAIL` when it is not (file missing or unreadable; line() == 0).
/// For semantic errors DETAIL is `FIELD_PATH = VALUE: WHAT IS WRONG` (or `FIELD_PATH: WHAT` when
/// the field is missing), and field_path() is the path, e.g. "agent[1].start.x". For syntax
/// errors DETAIL is the Protobuf text-format parser's message and field_path() is "".
class ScenarioError : public std::runtime_error {
 public:
  /// `line` and `column` are 1-based; pass 0 for both when the location is unknown.
  ScenarioError(std::string file, int line, int column, std::string field_path, std::string detail);

  /// The file name as given to the loader (or the display name for in-memory text).
  const std::string& file() const { return file_; }
  /// 1-based line of the offending text, 0 when unknown.
  int line() const { return line_; }
  /// 1-based column of the offending text, 0 when unknown.
  int column() const { return column_; }
  /// Field path of the offending value ("simulation.dt_s", "agent[0].start"); "" for syntax and
  /// I/O errors.
  const std::string& field_path() const { return field_path_; }
  /// The message without the `FILE:LINE:COL: error: ` prefix.
  const std::string& detail() const { return detail_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string field_path_;
  std::string detail_;
};

}  // namespace utm::scenario
