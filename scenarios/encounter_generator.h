// The encounter generator: the three-agent template with randomised geometry (schema message
// Encounters, docs/encounters.md). Built once from a validated scenario and its World; each
// call of generate() returns the World of one episode, a pure function of the episode seed.
//
// Per episode it draws (uniformly in the file's ranges): the mission direction and length, the
// cruise altitude, the target zone as a fraction of the Hero's nominal route, the adversary's
// start (range and bearing from the target zone relative to the mission direction, altitude
// relative to the cruise), the Friend's side and lateral offset, the adversary rules (when the
// file lists several modes) and the sensor / gust conditions. The mission centre is drawn
// uniformly among the positions that keep both ends boundary_margin_m inside the airspace.
// Draws whose straight route comes closer than planning.clearance_margin_m to an obstacle, or
// whose adversary starts inside one, are redrawn (same seed stream, up to kMaxAttempts).
// With airspace_margin_m the episode's airspace (the geofence the engine clamps to) shrinks to
// the encounter's horizontal bounding box grown by the drawn margin, within the file's airspace.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "scenarios/scenario.pb.h"
#include "utm/world.h"

namespace utm::scenario {

class EncounterGenerator {
 public:
  /// Draws tried per episode before generate() gives up.
  static constexpr int kMaxAttempts = 1000;

  /// `scenario` has `encounters` set and was validated by the loader; `base` is its World
  /// (buildWorld). Throws ScenarioError (located at `encounters`) when a few trial episodes
  /// cannot be generated (e.g. obstacles leave no room for the drawn missions).
  EncounterGenerator(const Scenario& scenario, World base, const std::string& display_name);

  /// The World of the episode with seed `episode_seed` (deterministic). Throws
  /// std::runtime_error after kMaxAttempts rejected draws.
  std::shared_ptr<const World> generate(std::uint64_t episode_seed) const;

 private:
  struct Interval {
    double lo = 0, hi = 0;
  };
  bool tryDraw(std::uint64_t key, std::uint64_t attempt, World& w) const;

  World base_;
  Interval length_, heading_, cruise_, target_, adv_range_, adv_bearing_, adv_alt_, offset_;
  Interval gps_, dropout_, gust_;
  Interval box_margin_;
  bool box_ = false;  ///< airspace_margin_m set: per-episode flyable box
  Encounters::Side side_ = Encounters::EITHER;
  std::vector<AdversaryMode> modes_;
  double margin_ = 2.0;
  double clearance_margin_ = 1.0;
};

/// Interval of `r` (`has`: field present) or [lo, hi] by default.
std::pair<double, double> rangeOr(const Range& r, bool has, double lo, double hi);

}  // namespace utm::scenario
