// Steady-state window of a fleet run for the density sweep (docs/corridors.md, "Density
// sweep"): the span of steps in which traffic is steady, from the first step the number of
// airborne drones reaches `fraction` x its peak to the last step it is still at or above that
// level, and the UTM metrics counted inside it.
//
// A SteadyStateRecorder is fed from a policy::FleetStepHook, i.e. once per state in which the
// controllers decide (states 0 .. steps-1 of the run; the final state is never decided in).
// Events are SeparationMetrics' (pair entries into conflict / LoS / NMAC / collision); an event
// is in the window when the pair enters during it. "Airborne" counts every flying slot
// (flights, Friends, interceptors), as FleetSim::airborne() and FleetRunResult::peak_airborne.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "utm/fleet_step.h"
#include "utm/separation_metrics.h"

namespace utm::experiments {

/// Metrics of a run inside its steady-state window.
struct SteadyWindowMetrics {
  int first_step = -1;  ///< first state of the window (FleetSim step index); -1: no window
  int last_step = -1;   ///< last state of the window, >= first_step; -1: no window
  double time_s = 0.0;  ///< (last_step - first_step + 1) x dt [s]; 0 without a window
  /// Sum over the window's states of airborne drones x dt / 3600 [drone h], >= 0.
  double flight_hours = 0.0;
  std::int64_t collisions = 0, nmac_events = 0, loss_events = 0, conflicts = 0;  ///< entries
  double los_pair_time_s = 0.0;    ///< sum over the window's states of pairs in LoS x dt [pair s]
  std::int64_t flights_ended = 0;  ///< flights that ended (landed, crashed) in the window
  std::int64_t goals_reached = 0;  ///< of those, flights that reached their goal
  /// Over the goal-reaching flights that ended in the window (NaN when none): mean path
  /// efficiency (flown / nominal length, RunMetrics::mean_path_efficiency), mean delay [s] and
  /// mean nominal flight time [s] of the flights with a defined delay.
  double mean_path_efficiency = NAN, mean_delay_s = NAN, mean_nominal_time_s = NAN;
};

/// Records one fleet run state by state (call record() from the run's FleetStepHook).
class SteadyStateRecorder {
 public:
  /// Records the state `sim` is in (sim.state().step must be the number of states recorded so
  /// far: call once per step, from the first).
  void record(const FleetSim& sim);

  /// Airborne drone-hours of the whole recorded run: sum over the recorded states of airborne
  /// drones x dt / 3600 [drone h], >= 0.
  double flightHours() const;

  /// The window for `fraction` (in (0, 1]; the level is fraction x the largest recorded airborne
  /// count) and its metrics; no window (first_step = -1, zero counts) when nothing flew.
  SteadyWindowMetrics window(double fraction) const;

 private:
  struct EndedFlight {
    int step = 0;  // first recorded state in which the flight had ended
    bool reached_goal = false;
    double path_efficiency = NAN, delay_s = NAN, nominal_time_s = 0.0;
  };

  double dt_s_ = 0.0;
  std::vector<int> airborne_;        // per recorded state
  std::vector<EventTotals> totals_;  // SeparationMetrics::Totals() in each recorded state
  std::vector<std::uint8_t> ended_;  // per slot: its end is in ended_flights_
  std::vector<EndedFlight> ended_flights_;
};

}  // namespace utm::experiments
