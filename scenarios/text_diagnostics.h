// Shared machinery of the text-format loaders (scenarios/loader.cc for the three-agent schema,
// scenarios/corridor_loader.cc for the corridor schema): reading a file under a size cap,
// parsing Protobuf text format with located syntax errors, field paths and their locations in
// the parsed text, number and string formatting for messages, and the generic value checks
// (finite numbers, ranges, ids) whose earliest finding becomes the one ScenarioError.
//
// Every message has the form of scenario_error.h: `FILE:LINE:COL: error: DETAIL`, 1-based, with
// DETAIL `FIELD_PATH = VALUE: WHAT` (or `FIELD_PATH: WHAT` for a missing field).
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scenarios/scenario_error.h"
#include "utm/geometry.h"

namespace utm::scenario {

/// Largest scenario file (any kind) the loaders read [bytes] (64 MiB); larger input is an error.
inline constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

/// Reads `file` whole. Throws ScenarioError (unlocated: `FILE: error: ...`) when its name is
/// not clean UTF-8 (isCleanUtf8; FILE is then the name as quoteText shows it), it does not
/// exist, is a directory or a device (`/dev/zero`; pipes are read), cannot be opened or read, or
/// is larger than kMaxTextFileBytes (read in chunks, so a pipe stops there).
std::string readTextFile(const std::filesystem::path& file);

/// Throws ScenarioError (unlocated) when `text` is larger than kMaxTextFileBytes.
void checkTextSize(std::string_view text, const std::string& display_name);

/// Parses `text` into `out` (cleared first) and records field locations into `tree`.
/// Throws ScenarioError for text larger than kMaxTextFileBytes (unlocated) and for syntax errors
/// (the parser's first error, located at the offending token, field_path() ""). `display_name`
/// is the file name of the messages.
void parseText(std::string_view text, const std::string& display_name,
               google::protobuf::Message& out, google::protobuf::TextFormat::ParseInfoTree& tree);

/// Shortest round-trip decimal form of `v` ("0.1", "-40", "inf", "nan").
std::string formatNumber(double v);
/// `(x, y, z)` with formatNumber coordinates [m].
std::string formatPoint(const utm::Vec3& v);
/// `[(lo), (hi)]` of a box [m].
std::string formatBox(const utm::Aabb& b);
/// `text` in double quotes, quotes and backslashes escaped, non-printable bytes as \xHH, cut
/// after 80 bytes with "..." (messages stay one short line even for a huge value).
std::string quoteText(std::string_view text);
/// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points above
/// U+10FFFF); control characters are allowed.
bool isValidUtf8(std::string_view s);
/// True when `s` is well-formed UTF-8 without ASCII control characters.
bool isCleanUtf8(std::string_view s);

/// A path from a root message type to a field, e.g. `agent[1].start.x`: (field, index) steps,
/// index -1 for a singular field or a repeated field as a whole.
class FieldPath {
 public:
  struct Step {
    const google::protobuf::FieldDescriptor* field;
    int index;
  };

  /// The empty path at message type `root` (e.g. Scenario::descriptor()).
  explicit FieldPath(const google::protobuf::Descriptor* root) : type_(root) {}

  /// The child field `name` of this (message-typed) path; `index` selects a repeated element.
  /// Throws std::logic_error for a name the schema does not have (a loader bug, not bad input).
  FieldPath operator()(std::string_view name, int index = -1) const;
  /// The child `field` (of this path's message type); `index` as in operator().
  FieldPath child(const google::protobuf::FieldDescriptor* field, int index) const;

  /// The last step's field (the path must not be empty).
  const google::protobuf::FieldDescriptor* field() const { return steps_.back().field; }
  const std::vector<Step>& steps() const { return steps_; }
  /// `agent[1].start.x`
  std::string str() const;

 private:
  const google::protobuf::Descriptor* type_;  // nullptr below a scalar field
  std::vector<Step> steps_;
};

/// A 1-based position in the text.
struct TextLocation {
  int line = 1;
  int column = 1;
};

/// Where `path` is written: the field itself when it was written, otherwise its nearest written
/// ancestor, otherwise 1:1. Elements of a list (`agent: [{...}, {...}]`) have no location of
/// their own; they fall back to the list's.
TextLocation locateField(const google::protobuf::TextFormat::ParseInfoTree& tree,
                         const FieldPath& path);

/// Parses a path string of FieldPath::str() form (`agent[1].start.x`) from message type `root`;
/// nullopt when a name is not a field of the schema or the syntax is wrong.
std::optional<FieldPath> parseFieldPath(const google::protobuf::Descriptor* root,
                                        std::string_view path);

/// Gives an error found after parsing (while building a World or a fleet: route planning, the
/// clearance map, ...) the location of its field: when `error` has no line but a field path and
/// its file() can be read and parsed as message type `root`, returns the error located at that
/// field (locateField); otherwise returns `error` unchanged.
ScenarioError locateBuildError(const ScenarioError& error,
                               const google::protobuf::Descriptor* root);

/// The findings of a semantic check of one parsed file; throwFirst() reports the earliest.
class Diagnostics {
 public:
  /// `tree` (the parse of `file`) must outlive this object.
  Diagnostics(const google::protobuf::TextFormat::ParseInfoTree& tree, std::string file)
      : tree_(tree), file_(std::move(file)) {}

  /// Records `PATH = VALUE: WHAT` at the location of `path`.
  void fail(const FieldPath& path, const std::string& value, const std::string& what);
  /// Records `PATH: WHAT` (a missing field, or a problem that is not about one value).
  void complain(const FieldPath& path, const std::string& what);

  /// Number of findings so far.
  std::size_t count() const { return findings_.size(); }
  /// Throws the finding at the earliest location (the first recorded among equals) as a
  /// ScenarioError; returns when there is none.
  void throwFirst() const;

  /// Checks every scalar anywhere in `m` (at path `at`), whatever the schema:
  ///   * a float/double that is NaN or infinite (`PATH = inf: not a finite number`) or whose
  ///     magnitude exceeds kMaxMagnitude (input_limits.h);
  ///   * a string that is not clean UTF-8 (isCleanUtf8: ids, names, paths), or for a field
  ///     named `description` not valid UTF-8 (isValidUtf8; tabs and newlines allowed).
  void checkScalars(const google::protobuf::Message& m, const FieldPath& at);
  /// Double field `name` of `m` (at path `at`) must be > 0; an unset field is checked at its
  /// schema default and the value marked "(default)".
  void positive(const google::protobuf::Message& m, const FieldPath& at, std::string_view name);
  /// Double field `name` must be >= 0 (as positive()).
  void nonNegative(const google::protobuf::Message& m, const FieldPath& at, std::string_view name);
  /// Int32 field `name` must be >= `min` (as positive()).
  void atLeast(const google::protobuf::Message& m, const FieldPath& at, std::string_view name,
               int min);
  /// Int32 field `name` must be <= `max` (as positive()); `why` ends the message.
  void atMost(const google::protobuf::Message& m, const FieldPath& at, std::string_view name,
              int max, const std::string& why);
  /// Double field `name` must lie in [lo, hi] (as positive()); `why` ends the message.
  void within(const google::protobuf::Message& m, const FieldPath& at, std::string_view name,
              double lo, double hi, const std::string& why);
  /// Repeated field `name` of `m` has at most `max` elements; otherwise `NAME[MAX]: beyond the
  /// limit of MAX entries (the file has N; WHY)` at the first element beyond the bound.
  void atMostEntries(const google::protobuf::Message& m, const FieldPath& at, std::string_view name,
                     int max, const std::string& why);
  /// Double field `name` must satisfy `ok`; otherwise `PATH = VALUE: WHAT` (as positive()).
  template <class Pred>
  void checkDouble(const google::protobuf::Message& m, const FieldPath& at, std::string_view name,
                   Pred ok, const std::string& what) {
    const FieldPath p = at(name);
    const double v = m.GetReflection()->GetDouble(m, p.field());
    if (!ok(v)) fail(p, formatNumber(v) + defaultMark(m, p.field()), what);
  }

  /// String field `id` of `m` (at `at`, an element of the repeated field of `what`s) must be
  /// set, non-empty, clean UTF-8 (isCleanUtf8) and not used by an earlier element:
  /// `first_index` maps the ids seen so far to their element index. Returns true when the id
  /// is usable (set, non-empty, clean), duplicate or not.
  bool checkId(const google::protobuf::Message& m, const FieldPath& at, const char* what,
               std::map<std::string, int>& first_index);

 private:
  struct Finding {
    TextLocation loc;
    std::string path;
    std::string detail;
  };

  static std::string defaultMark(const google::protobuf::Message& m,
                                 const google::protobuf::FieldDescriptor* f);

  const google::protobuf::TextFormat::ParseInfoTree& tree_;
  std::string file_;
  std::vector<Finding> findings_;
};

}  // namespace utm::scenario
