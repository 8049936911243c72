// Reads a SUMO FCD XML file as `utm run --fcd-output` and `utm serve --fcd-output` write it
// (utm/fcd_writer.h): <fcd-export><timestep time="T"><vehicle id x y z type .../>...</timestep>
// ...</fcd-export>. Only what the viewer needs is kept: per timestep the vehicles' id, x, y, z
// (default 0), type (the drone's kind) and, when present, the --fcd-explain attributes
// xai_action and xai_top1..3. Other elements and attributes are skipped.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "tools/viewer/replay.h"

namespace utm::viewer {

/// Largest FCD file read [bytes] (1 GiB, the bound `utm run` writes).
inline constexpr std::size_t kMaxFcdBytes = std::size_t{1} << 30;
/// Largest number of distinct vehicles and of timesteps in one file.
inline constexpr std::size_t kMaxFcdVehicles = 100000;
inline constexpr std::size_t kMaxFcdTimesteps = 1000000;

/// Bad viewer input. what() is `FILE:LINE:COL: error: DETAIL` (or `FILE: error: DETAIL` when
/// there is no location).
class ViewInputError : public std::runtime_error {
 public:
  /// `line`, `column` 1-based; 0 for both when unknown.
  ViewInputError(const std::string& file, int line, int column, const std::string& detail);
};

/// Parses FCD `text`; `display_name` names it in errors. Throws ViewInputError, located at the
/// offending text, for: text that is not FCD (no <fcd-export>), an unterminated tag, comment or
/// attribute, a <vehicle> outside a <timestep>, a missing id, x or y, a number that is not
/// finite, timestep times that do not increase, a vehicle twice in one timestep, more than
/// kMaxFcdVehicles vehicles or kMaxFcdTimesteps timesteps, and a file without any timestep.
/// The returned replay has drones (in order of first appearance) and frames; no scene.
Replay parseFcd(std::string_view text, const std::string& display_name);

/// Reads `path` (a regular file of at most kMaxFcdBytes) and parses it. Throws ViewInputError.
Replay readFcd(const std::string& path);

}  // namespace utm::viewer
