// Fleet runs for corridors: many drones with staggered departures (AgentSpec::depart_step),
// landing at their goals, adversarial interceptors with a limited life (AgentSpec::expire_step),
// plus conflict detection and UTM metrics (ConflictDetector / SeparationMetrics,
// docs/corridors.md). The physics is utm::step, the one engine; a FleetSim adds the sensing
// and the accounting around it.
//
// One fleet step is two calls, so that controllers see the detector's output:
//   sense()   makes encounters() describe the current state: the conflict detector's pairs
//             among the flying drones plus the pairs that collided in the last step
//             (SimState::contacts, the engine's swept test) as collision encounters. Detection
//             runs once per state (advance() already ran it for the state it leaves).
//   advance() utm::step with the controllers' actions (simultaneous moves, swept collisions,
//             landings, interceptor passes, departures, GPS); a move clamped at the airspace or
//             ending outside Fleet::tube flags the geofence; flights that crashed or landed end;
//             then detection on the new state, and the metrics account it (every step's end
//             state once; formation pairs are excluded except for collisions).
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

/// A generated fleet: the World (one AgentSpec per drone, every spec has a route; departures
/// and interceptor lifetimes are AgentSpec::depart_step / expire_step; world.hero = -1 and
/// sim.collision_scope = kAllPairs) plus per-drone fleet data. All vectors have world.size()
/// entries. Interceptors are Role::kAdversary agents whose AgentSpec::target is the slot they
/// chase (so utm::referenceDirection faces their own target, as the template's Adversary faces
/// the Hero); their one-point route = the planned encounter point orients their action frame
/// only while the target is not flying; world.rules.mode = kSingleAttack ends them after one
/// pass.
struct Fleet {
  World world;
  std::vector<FlightKind> kind;
  std::vector<int> partner;     ///< formation partner (cooperative pairs), -1 if none
  ConflictParams conflict;      ///< separation thresholds of the detector and metrics
  int max_steps = 1000;         ///< run length [steps], >= 1
  double pursuit_lead_s = 0.5;  ///< interceptor pursuit lead time [s], >= 0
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
  /// Departure step of drone i (world.agents[i].depart_step).
  int departStep(int i) const { return world.agents[i].depart_step; }
  /// Throws std::invalid_argument when a vector size or an index is inconsistent (also: an
  /// interceptor that is not Role::kAdversary or has no target, a target on another kind, a
  /// world with a Hero or a collision scope other than kAllPairs).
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
  /// Second half: `actions` (discrete drones) and `velocities` (ActionMode::kVelocity drones,
  /// [m/s]; may be empty when there are none) have one entry per slot; entries of drones not
  /// flying are ignored (see utm::step).
  void advance(std::span<const int> actions, std::span<const Vec3> velocities = {});
  /// True when the run is over.
  bool done() const;
  /// Ends every flight still airborne or scheduled (reached_goal = false); idempotent.
  void finish();

  /// Hand-over to an outside controller (a TraCI client). While drone i is held and flying it
  /// is outside the engine's step: its action is ignored, it keeps the pose place() gives it,
  /// it takes part in no swept collision test (drone or obstacle) and does not advance along its
  /// route or land; an interceptor chasing it loses its target for that step (and deactivates,
  /// as when a target lands). The conflict detector and the metrics still see it at its pose,
  /// and its velocity is its displacement over the step / dt. held == false hands it back: the
  /// engine moves it again from its pose. i in [0, size()).
  void setHeld(int i, bool held);
  /// True while drone i is held (see setHeld).
  bool held(int i) const { return held_[i] != 0; }
  /// Puts flying drone i at `pos` [m] facing the horizontal unit vector `heading` (z = 0); the
  /// caller checks that the pose is inside world.airspace and outside obstacles. Meant for held
  /// drones; a drone that is not held moves on from there with the next step.
  void place(int i, const Vec3& pos, const Vec3& heading);

  /// Threads of the conflict detection (ConflictDetector::set_threads; >= 1, default 1).
  /// Results are identical at any thread count.
  void setThreads(int threads) { detector_.set_threads(threads); }

  const Fleet& fleet() const { return fleet_; }
  const SimState& state() const { return state_; }
  /// Encounters of the last sense() (formation pairs included), sorted by (i, j): the
  /// detector's output among flying drones plus the pairs that collided in the last step.
  std::span<const PairEncounter> encounters() const { return encounters_; }
  const ConflictDetector& detector() const { return detector_; }
  const SeparationMetrics& metrics() const { return metrics_; }
  /// Flying drones at the last detection and the largest such number so far.
  int airborne() const { return airborne_; }
  int peakAirborne() const { return peak_airborne_; }
  /// 1 for flying slots (after the last sense()/advance()).
  std::span<const std::uint8_t> activeMask() const { return active_; }

 private:
  void endFlight(int i, bool reached);
  void detect();

  const Fleet& fleet_;
  SimState state_;
  ConflictDetector detector_;
  SeparationMetrics metrics_;
  int last_departure_ = 0;  // largest AgentSpec::depart_step
  int detected_step_ = -1;  // state_.step of the last detect()
  std::vector<std::uint8_t> active_;
  std::vector<std::uint8_t> geofence_;  // clamped or outside Fleet::tube at the last advance()
  std::vector<std::uint8_t> ended_;
  std::vector<AgentStatus> before_;  // status at the start of the last advance()
  std::vector<int> hits_before_;     // geofence hits at the start of the last advance()
  std::vector<std::uint8_t> held_;   // setHeld
  std::vector<Vec3> held_from_;      // held drones: position at the end of the last advance()
  std::vector<PairEncounter> encounters_;
  std::vector<PairEncounter> filtered_;
  int airborne_ = 0;
  int peak_airborne_ = 0;
  bool finished_ = false;
};

}  // namespace utm
