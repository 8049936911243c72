#include "tools/experiments/sweep_window.h"

#include <algorithm>
#include <cassert>

namespace utm::experiments {

void SteadyStateRecorder::record(const FleetSim& sim) {
  assert(sim.state().step == static_cast<int>(airborne_.size()));
  dt_s_ = sim.fleet().world.sim.dt;
  airborne_.push_back(sim.airborne());
  const SeparationMetrics& m = sim.metrics();
  totals_.push_back(m.Totals());
  ended_.resize(m.num_flights(), 0);
  for (std::size_t i = 0; i < m.num_flights(); ++i) {
    const FlightMetrics& f = m.flight(i);
    if (ended_[i] != 0 || !f.ended) continue;
    ended_[i] = 1;
    ended_flights_.push_back(
        {sim.state().step, f.reached_goal, f.path_efficiency, f.delay_s, f.nominal_time_s});
  }
}

double SteadyStateRecorder::flightHours() const {
  double s = 0.0;
  for (const int a : airborne_) s += a * dt_s_;
  return s / 3600.0;
}

SteadyWindowMetrics SteadyStateRecorder::window(double fraction) const {
  SteadyWindowMetrics w;
  const int peak = airborne_.empty() ? 0 : *std::max_element(airborne_.begin(), airborne_.end());
  if (peak == 0) return w;
  const double level = fraction * peak;
  const int n = static_cast<int>(airborne_.size());
  int a = 0, b = n - 1;
  while (airborne_[a] < level) ++a;
  while (airborne_[b] < level) --b;
  w.first_step = a;
  w.last_step = b;
  w.time_s = (b - a + 1) * dt_s_;
  for (int t = a; t <= b; ++t) w.flight_hours += airborne_[t] * dt_s_;
  w.flight_hours /= 3600.0;
  // totals_[t] has accounted the states 1..t: entries in states a..b = totals_[b] - totals_[a-1].
  const EventTotals before = a > 0 ? totals_[a - 1] : EventTotals{};
  const EventTotals& end = totals_[b];
  w.collisions = end.collisions - before.collisions;
  w.nmac_events = end.nmac_events - before.nmac_events;
  w.loss_events = end.loss_events - before.loss_events;
  w.conflicts = end.conflicts - before.conflicts;
  w.los_pair_time_s = end.los_pair_time_s - before.los_pair_time_s;
  GoalFlightMeans goal;
  for (const EndedFlight& f : ended_flights_) {
    if (f.step < a || f.step > b) continue;
    ++w.flights_ended;
    if (!f.reached_goal) continue;
    ++w.goals_reached;
    goal.add(f.path_efficiency, f.delay_s, f.nominal_time_s);
  }
  w.mean_path_efficiency = goal.pathEfficiency();
  w.mean_delay_s = goal.delay();
  w.mean_nominal_time_s = goal.nominalTime();
  return w;
}

}  // namespace utm::experiments
