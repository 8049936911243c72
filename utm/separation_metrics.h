// UTM safety and efficiency metrics of one run, accumulated step by step from the conflict
// detector's output: event counts (collisions, NMAC, LoS, conflicts as distinct pair entries),
// time in LoS, intrusion severity, intrusion prevention rate, geofence violations, goal rate,
// path efficiency and delay, per run and per flight. Precise definitions:
// docs/conflicts-and-metrics.md.
//
// A "flight" is a drone slot index of the detector's input: one slot is one flight for the whole
// run (inactive before departure and after landing). Slots may be added as the run goes on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "utm/conflict_detector.h"

namespace utm {

/// What a flight reports when it ends (landed at its goal, crashed, timed out...).
struct FlightResult {
  bool reached_goal = false;      ///< landed within the goal radius
  double flown_length_m = 0.0;    ///< length of the flown trajectory [m], >= 0
  double nominal_length_m = 0.0;  ///< length of the planned nominal route [m], > 0 to count
  double flight_time_s = 0.0;     ///< departure to end of flight [s], >= 0
  double nominal_time_s = 0.0;    ///< nominal route length / nominal speed [s], >= 0
};

/// Per-flight metrics.
struct FlightMetrics {
  int conflicts = 0;             ///< conflict events involving this flight
  int loss_events = 0;           ///< LoS events involving this flight
  int nmac_events = 0;           ///< NMAC events involving this flight
  int collisions = 0;            ///< collision events involving this flight
  int geofence_violations = 0;   ///< geofence violation events of this flight
  double los_time_s = 0.0;       ///< time in LoS with at least one other drone [s]
  double geofence_time_s = 0.0;  ///< time flagged outside the geofence [s]
  double max_severity = 0.0;     ///< largest intrusion severity of its LoS pairs, in [0, 1]
  /// Largest number of other flights this flight was in conflict with at one step, >= 0
  /// (>= 2: a multi-aircraft conflict).
  int max_conflict_degree = 0;
  bool ended = false;             ///< EndFlight was called
  bool reached_goal = false;      ///< from FlightResult
  double flown_length_m = 0.0;    ///< from FlightResult [m]
  double nominal_length_m = 0.0;  ///< from FlightResult [m]
  double nominal_time_s = 0.0;    ///< from FlightResult [s]
  /// flown / nominal length (1 = flew the nominal route, > 1 longer); NaN when not ended or the
  /// nominal length is not > 0.
  double path_efficiency = std::numeric_limits<double>::quiet_NaN();
  /// flight_time - nominal_time [s] (> 0 late); NaN when not ended.
  double delay_s = std::numeric_limits<double>::quiet_NaN();
};

/// Whole-run metrics (see docs/conflicts-and-metrics.md for each definition).
struct RunMetrics {
  std::int64_t steps = 0;          ///< Step calls
  double time_s = 0.0;             ///< simulated time, sum of dt [s]
  std::int64_t collisions = 0;     ///< distinct pair entries into collision
  std::int64_t nmac_events = 0;    ///< distinct pair entries into NMAC
  std::int64_t loss_events = 0;    ///< distinct pair entries into LoS
  std::int64_t conflicts = 0;      ///< distinct pair entries into conflict
  double los_pair_time_s = 0.0;    ///< sum over steps of (pairs in LoS) x dt [pair s]
  double los_flight_time_s = 0.0;  ///< sum over flights of FlightMetrics::los_time_s [s]
  double max_severity = 0.0;       ///< largest severity of any LoS pair-step, in [0, 1]
  /// Mean over LoS events of each event's peak severity, in [0, 1]; 0 without LoS events.
  double mean_severity = 0.0;
  /// 1 - loss_events / conflicts; 1 when there were no conflicts (hence no LoS). Can be < 0 if
  /// pairs re-enter LoS within one conflict.
  double intrusion_prevention_rate = 1.0;
  std::int64_t geofence_violations = 0;  ///< sum of the flights' geofence violations
  std::int64_t flights = 0;              ///< flight slots seen
  std::int64_t flights_ended = 0;        ///< flights with an EndFlight result
  std::int64_t goals_reached = 0;        ///< ended flights that reached their goal
  double goal_rate = 0.0;                ///< goals_reached / flights_ended; 0 when none ended
  /// Mean FlightMetrics::path_efficiency over goal-reaching flights with a defined value;
  /// NaN when there is none.
  double mean_path_efficiency = 0.0;
  double mean_delay_s = 0.0;  ///< mean delay over goal-reaching flights [s]; NaN when none
  /// Mean FlightResult::nominal_time_s over the flights averaged in mean_delay_s [s]; NaN when
  /// none.
  double mean_nominal_time_s = 0.0;
  std::int64_t conflict_flights = 0;  ///< flight slots with at least one conflict event
  /// Flight slots that were at some step in conflict with >= 2 others at once
  /// (FlightMetrics::max_conflict_degree >= 2).
  std::int64_t multi_conflict_flights = 0;
};

/// Running event totals after the Step calls so far: the same values as the fields of
/// Summary() with the same names, in O(1).
struct EventTotals {
  std::int64_t steps = 0;        ///< Step calls
  std::int64_t collisions = 0;   ///< distinct pair entries into collision
  std::int64_t nmac_events = 0;  ///< distinct pair entries into NMAC
  std::int64_t loss_events = 0;  ///< distinct pair entries into LoS
  std::int64_t conflicts = 0;    ///< distinct pair entries into conflict
  double los_pair_time_s = 0.0;  ///< sum over steps of (pairs in LoS) x dt [pair s]
};

/// Sums of the per-flight metrics over a group of flight slots (e.g. the flights a controller
/// flies): a pair event between two members counts once for each, so the per-flight rates
/// (x / flights_ended) are the mean over the group's ended flights of the events each was in.
struct FlightGroupTotals {
  std::int64_t flights = 0;        ///< member slots
  std::int64_t flights_ended = 0;  ///< members with an EndFlight result
  std::int64_t goals_reached = 0;  ///< ended members that reached their goal
  std::int64_t collisions = 0;     ///< sum of FlightMetrics::collisions
  std::int64_t nmac_events = 0;    ///< sum of FlightMetrics::nmac_events
  std::int64_t loss_events = 0;    ///< sum of FlightMetrics::loss_events
  double los_time_s = 0.0;         ///< sum of FlightMetrics::los_time_s [s]
};

/// Means over goal-reaching flights of path efficiency, delay and nominal flight time (NaN while
/// no flight with a finite value was added); shared by the run metrics and windowed summaries.
struct GoalFlightMeans {
  /// Adds one goal-reaching flight; non-finite path_efficiency / delay_s values are skipped.
  void add(double path_efficiency, double delay_s, double nominal_time_s);
  double pathEfficiency() const;  ///< mean flown / nominal length
  double delay() const;           ///< mean delay [s]
  double nominalTime() const;     ///< mean nominal time of the flights with a delay [s]

 private:
  double eff_sum_ = 0.0, delay_sum_ = 0.0, nominal_sum_ = 0.0;
  std::int64_t eff_n_ = 0, delay_n_ = 0;
};

/// Accumulates the metrics of one run. Feed every step's detector output in step order.
/// After warm-up Step allocates only when the number of flights or pairs grows.
class SeparationMetrics {
 public:
  /// num_flights: initial number of flight slots (grown automatically by Step/EndFlight).
  explicit SeparationMetrics(std::size_t num_flights = 0);

  /// Grows the number of flight slots to at least num_flights (never shrinks).
  void Reserve(std::size_t num_flights);

  /// Accounts one step of length dt_s [s] (> 0; non-positive or non-finite values count as 0
  /// time but still advance event tracking). `encounters`: the detector output of this step,
  /// sorted by (i, j) with i < j (asserted). `outside_geofence`: empty, or one flag per flight
  /// slot, nonzero when that drone is outside its geofence this step; a violation event is a
  /// step at which the flag turns on.
  void Step(std::span<const PairEncounter> encounters, double dt_s,
            std::span<const std::uint8_t> outside_geofence = {});

  /// Adds `count` (>= 0; negative ignored) geofence violations counted by the caller.
  void AddGeofenceViolations(std::size_t flight, int count);

  /// Records the end of a flight. A second call for the same flight replaces the first.
  void EndFlight(std::size_t flight, const FlightResult& result);

  /// Metrics of the run so far (LoS events still open count with their peak so far).
  RunMetrics Summary() const;
  /// Event totals so far (O(1), for per-step series; see EventTotals).
  EventTotals Totals() const;
  /// Totals of the flights i < num_flights() with member[i] != 0 (slots past member.size() are
  /// not members).
  FlightGroupTotals GroupTotals(std::span<const std::uint8_t> member) const;
  /// Number of flight slots.
  std::size_t num_flights() const { return flights_.size(); }
  /// Per-flight metrics; flight < num_flights().
  const FlightMetrics& flight(std::size_t flight) const { return flights_[flight]; }

 private:
  struct PairState {
    std::uint64_t key = 0;       // (i << 32) | j
    std::uint8_t flags = 0;      // encounter_flag bits at the last step
    double peak_severity = 0.0;  // peak of the current LoS event
  };
  void CloseLossEvent(const PairState& s);

  std::vector<FlightMetrics> flights_;
  std::vector<std::uint8_t> prev_geofence_;
  std::vector<std::uint64_t> los_stamp_;     // last step index a flight got LoS time (+1)
  std::vector<std::uint64_t> degree_stamp_;  // last step index a flight's degree_ was counted
  std::vector<int> degree_;                  // conflicts of a flight at step degree_stamp_
  std::vector<PairState> prev_, cur_;
  RunMetrics run_;
  double closed_severity_sum_ = 0.0;
};

}  // namespace utm
