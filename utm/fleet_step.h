// Fleet simulation for corridor runs: many drones with staggered departures, landing at their
// goals, adversarial interceptors with a limited life, and conflict detection + UTM metrics
// through the existing ConflictDetector / SeparationMetrics (docs/corridors.md).
//
// One fleet step is two calls, so that controllers see the detector's output:
//   sense()   departures due at this step take off; the conflict detector runs on the current
//             state (active = flying drones); the metrics account this step (formation pairs
//             are excluded except for collisions); drones in a collision pair crash.
//   advance() every flying drone moves by its action (utm::moveDrone; a move clamped at the
//             airspace or ending outside Fleet::tube flags the geofence), routes advance,
//             flights within the goal radius of their goal on the last leg land, interceptors
//             are deactivated after one pass, when their target is gone or when their life ends;
//             GPS errors are redrawn; the step counter advances.
// The run is over (done()) at Fleet::max_steps or when every flight has departed and nothing
// flies; finish() then ends every flight still in the air as not having reached its goal.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "utm/conflict_detector.h"
#include "utm/polyline_tube.h"
#include "utm/separation_metrics.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

/// What kind of drone a fleet slot is.
enum class FlightKind : std::uint8_t {
  kCooperative,     ///< runs the avoidance controller (Hero policy / MVP / none)
  kNonCooperative,  ///< flies its nominal route, ignores other traffic
  kInterceptor,     ///< adversarial interceptor (Role::kAdversary) chasing AgentSpec::target
};

/// Name of a kind ("cooperative", "noncooperative", "interceptor").
const char* flightKindName(FlightKind k);

/// A generated fleet: the World (one AgentSpec per drone, every spec has a route) plus per-drone
/// fleet data. All vectors have world.size() entries. Interceptors are Role::kAdversary agents
/// whose AgentSpec::target is the slot they chase (so utm::referenceDirection faces their own
/// target, as the template's Adversary faces the Hero); their one-point route = the planned
/// encounter point orients their action frame only while the target is not flying.
struct Fleet {
  World world;
  std::vector<FlightKind> kind;
  std::vector<int> depart_step;  ///< step at which the drone takes off, >= 0
  std::vector<int> partner;      ///< formation partner (cooperative pairs), -1 if none
  std::vector<int> expire_step;  ///< interceptors: step at which they give up; -1 otherwise
  ConflictParams conflict;       ///< separation thresholds of the detector and metrics
  int max_steps = 1000;          ///< run length [steps], >= 1
  double pursuit_lead_s = 0.5;   ///< interceptor pursuit lead time [s], >= 0
  /// Polyline-tube corridors: the geofence. world.airspace is then the tube's bounding box
  /// (moves are clamped to it, clearances see its faces) and a drone also violates the geofence
  /// while it is outside the tube (horizontal distance from the centreline > width / 2).
  /// Empty for box corridors (geofence = world.airspace).
  std::optional<PolylineTube> tube;

  int size() const { return world.size(); }
  /// True for slots that are flights (count in goal rate, path efficiency, delay).
  bool isFlight(int i) const { return kind[i] != FlightKind::kInterceptor; }
  /// Interceptors: the drone slot they chase (world.agents[i].target); -1 otherwise.
  int target(int i) const { return world.agents[i].target; }
  /// Throws std::invalid_argument when a vector size or an index is inconsistent (also: an
  /// interceptor that is not Role::kAdversary or has no target, a target on another kind).
  void validate() const;
};

/// Runs one fleet. Holds references to `fleet` (must outlive the sim). Not thread-safe; one sim
/// per thread (a Fleet may be shared read-only by many sims).
class FleetSim {
 public:
  /// `seed` seeds the GPS noise stream. Throws std::invalid_argument if fleet.validate() does.
  FleetSim(const Fleet& fleet, std::uint64_t seed, DetectionMode mode = DetectionMode::kGrid);

  /// First half of a step (see the file comment). Call once per step before advance().
  void sense();
  /// Second half: `actions` has one entry per slot (entries of drones not flying are ignored).
  void advance(std::span<const int> actions);
  /// True when the run is over.
  bool done() const;
  /// Ends every flight still airborne or scheduled (reached_goal = false); idempotent.
  void finish();

  const Fleet& fleet() const { return fleet_; }
  const SimState& state() const { return state_; }
  /// Encounters of the last sense() (formation pairs included), sorted by (i, j).
  std::span<const PairEncounter> encounters() const { return detector_.encounters(); }
  const ConflictDetector& detector() const { return detector_; }
  const SeparationMetrics& metrics() const { return metrics_; }
  /// Flying drones at the last sense() and the largest such number so far.
  int airborne() const { return airborne_; }
  int peakAirborne() const { return peak_airborne_; }
  /// 1 for flying slots (after the last sense()/advance()).
  std::span<const std::uint8_t> activeMask() const { return active_; }

 private:
  void endFlight(int i, bool reached);

  const Fleet& fleet_;
  SimState state_;
  ConflictDetector detector_;
  SeparationMetrics metrics_;
  std::vector<int> departure_order_;  // slots by (depart_step, slot)
  std::size_t next_departure_ = 0;
  std::vector<std::uint8_t> active_;
  std::vector<std::uint8_t> geofence_;  // clamped or outside Fleet::tube at the last advance()
  std::vector<std::uint8_t> ended_;
  std::vector<PairEncounter> filtered_;
  int airborne_ = 0;
  int peak_airborne_ = 0;
  bool finished_ = false;
};

}  // namespace utm
