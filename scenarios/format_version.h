// Versions of the scenario text formats: the top-level `format_version` field of a three-agent
// scenario (scenarios/scenario.proto) and of a corridor scenario (scenarios/corridor.proto).
// A file without the field is of the current version; a file of a newer version than this build
// knows is refused with one located message, even when it uses fields this schema lacks:
//   FILE:LINE:COL: error: format_version 2 is newer than this utm supports (1)
#pragma once

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <string>
#include <string_view>

namespace utm::scenario {

/// Newest three-agent scenario format (Scenario.format_version) this build reads.
inline constexpr int kScenarioFormatVersion = 1;
/// Newest corridor scenario format (CorridorScenario.format_version) this build reads.
inline constexpr int kCorridorFormatVersion = 1;

/// Parses `text` into `out` as parseText (text_diagnostics.h) does, then checks the top-level
/// int32 field `format_version` of `out`'s message type: absent, or in [1, supported]. Throws
/// ScenarioError located at the field for a version < 1 or > `supported`. When the text does not
/// parse, it is read again leniently (unknown fields and enum values skipped) for its version
/// alone: a newer version gives the version error, otherwise the syntax error is thrown.
void parseVersionedText(std::string_view text, const std::string& display_name,
                        google::protobuf::Message& out,
                        google::protobuf::TextFormat::ParseInfoTree& tree, int supported);

}  // namespace utm::scenario
