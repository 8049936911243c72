// SUMO floating-car-data (FCD) output: <fcd-export><timestep time=".."><vehicle id x y z angle
// type speed/>...</timestep></fcd-export>, readable by SUMO's tools (traceExporter.py, plotting
// scripts). Angles are SUMO's: degrees, 0 = north, clockwise. Numbers are printed with fixed
// precision so the same run gives byte-identical files.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// Streams FCD XML to an output stream. Not thread-safe.
class FcdWriter {
 public:
  /// Writes the XML header to `out`, which must outlive the writer.
  explicit FcdWriter(std::ostream& out);
  /// Writes the footer if close() was not called.
  ~FcdWriter();
  FcdWriter(const FcdWriter&) = delete;
  FcdWriter& operator=(const FcdWriter&) = delete;

  /// Writes one <timestep> at `time` [s] with every drone that is flying (and those that
  /// landed or crashed during the last step, so the final position is recorded). Vehicle ids
  /// are AgentSpec::id + `id_suffix`; the type is the role (hero, friend, adversary).
  /// `extra_attributes`, when non-null, holds per drone a string of extra XML attributes
  /// (already escaped, e.g. ` xai_top1="adv_ttc"`), appended to the vehicle element.
  void writeStep(const World& world, const SimState& state, double time,
                 std::string_view id_suffix = {},
                 const std::vector<std::string>* extra_attributes = nullptr);

  /// Writes the footer; further calls do nothing.
  void close();

 private:
  std::ostream& out_;
  bool closed_ = false;
  std::vector<AgentStatus> last_status_;
};

/// `text` with the five XML special characters replaced by entities (for attribute values).
std::string xmlEscape(std::string_view text);

/// Decimals used for FCD times: the fewest (>= 2, SUMO's default, at most 6) that print every
/// multiple of `dt` [s] exactly.
int timeDecimals(double dt);

/// Role name used as FCD vehicle type ("hero", "friend", "adversary").
const char* roleName(Role r);

/// SUMO angle [deg, 0 = north, clockwise, in [0, 360)] of a horizontal heading vector.
double sumoAngle(const Vec3& heading);

}  // namespace utm
