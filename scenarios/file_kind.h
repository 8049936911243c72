// The loader front end: which kind of scenario a Protobuf text-format file is, decided from the
// file's own top-level field names, never from its name.
//
// Kinds and their schemas:
//   three-agent scenario   scenarios/scenario.proto, message utm.scenario.Scenario
//   corridor scenario      scenarios/corridor.proto, message utm.scenario.CorridorScenario
//   co-simulation scenario cosim.proto of the SUMO co-simulation (tools/), CosimScenario
//
// A file is of kind K when one of its top-level fields belongs to K's schema only (`agent` is
// three-agent, `vertiport` corridor, `utm_scenario` co-simulation); fields every kind may have
// (`name`, `seed`, `obstacle`, ...) decide nothing. The names are read with Protobuf's
// tokenizer, before and independently of any schema, so a file of the wrong kind gets one clear
// message instead of the schema parser's `no field named ...`.
//
// Why the co-simulation names are a list here: this library sits below tools/ in the one-way
// dependency order (utm <- scenarios <- ... <- tools) and must not include the co-simulation's
// generated code, which lives (and moves) under tools/. The two other kinds' names come from
// their generated descriptors. tests/scenarios/file_kind_test.cc compares the list with the
// CosimScenario message of the cosim.proto it finds under tools/, so the two cannot drift.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"

namespace utm::scenario {

/// The kinds of scenario file.
enum class FileKind {
  kThreeAgent,  ///< the paper's Hero/Friend/Adversary template (`utm run`, `utm serve`)
  kCorridor,    ///< a corridor with vertiports and generated traffic (`utm sweep`, `utm regress`)
  kCosim,       ///< a three-agent scenario co-simulated with SUMO (`utm cosim`)
};

/// Every kind, in enum order.
inline constexpr FileKind kAllFileKinds[] = {FileKind::kThreeAgent, FileKind::kCorridor,
                                             FileKind::kCosim};

/// Human name for messages: "three-agent scenario", "corridor scenario",
/// "co-simulation scenario".
std::string_view fileKindName(FileKind kind);

/// The top-level field names of the kind's schema, in schema order.
std::vector<std::string> topLevelFields(FileKind kind);

/// What made a file a kind: its first top-level field (in file order) that only that kind's
/// schema has.
struct FileKindMatch {
  FileKind kind = FileKind::kThreeAgent;
  std::string field;   ///< e.g. "vertiport"
  TextLocation where;  ///< 1-based location of that field's name
};

/// A file that is positively of another kind than the one asked for (see requireFileKind).
class FileKindError : public ScenarioError {
 public:
  FileKindError(const std::string& file, const FileKindMatch& found, FileKind expected);
  /// The kind the file is, and the field that shows it.
  const FileKindMatch& found() const { return found_; }
  /// The kind that was asked for.
  FileKind expected() const { return expected_; }

 private:
  FileKindMatch found_;
  FileKind expected_;
};

/// Decides the kind of `text` (`display_name` names it in messages). Throws ScenarioError, never
/// anything else, when
///   - the text is larger than kMaxTextFileBytes (unlocated);
///   - no top-level field belongs to one kind only (an empty file, only shared fields, unknown
///     names, text that is not text format): located at the first top-level name no schema has,
///     else where the top level stops making sense, else 1:1; the message lists the fields each
///     kind is recognised by;
///   - fields of two kinds are mixed: located at the first field of the kind seen second.
FileKindMatch decideFileKind(std::string_view text, const std::string& display_name);

/// Reads `file` (readTextFile: same errors) and decides its kind.
FileKindMatch decideFileKindOfFile(const std::filesystem::path& file);

/// For loaders of one schema: throws FileKindError when `text` has a top-level field that only
/// another kind's schema has and none that only `expected`'s has (a corridor file given to the
/// three-agent loader). Otherwise returns, leaving every other problem (unknown names, mixed
/// kinds, syntax) to the schema's own parser and its located messages.
void requireFileKind(std::string_view text, const std::string& display_name, FileKind expected);

}  // namespace utm::scenario
