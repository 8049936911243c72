#include "utm/separation_metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace utm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t PairKey(std::int32_t i, std::int32_t j) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
         static_cast<std::uint32_t>(j);
}

}  // namespace

void GoalFlightMeans::add(double path_efficiency, double delay_s, double nominal_time_s) {
  if (std::isfinite(path_efficiency)) {
    eff_sum_ += path_efficiency;
    ++eff_n_;
  }
  if (std::isfinite(delay_s)) {
    delay_sum_ += delay_s;
    nominal_sum_ += nominal_time_s;
    ++delay_n_;
  }
}

double GoalFlightMeans::pathEfficiency() const {
  return eff_n_ > 0 ? eff_sum_ / static_cast<double>(eff_n_) : kNaN;
}
double GoalFlightMeans::delay() const {
  return delay_n_ > 0 ? delay_sum_ / static_cast<double>(delay_n_) : kNaN;
}
double GoalFlightMeans::nominalTime() const {
  return delay_n_ > 0 ? nominal_sum_ / static_cast<double>(delay_n_) : kNaN;
}

SeparationMetrics::SeparationMetrics(std::size_t num_flights) { Reserve(num_flights); }

void SeparationMetrics::Reserve(std::size_t num_flights) {
  if (num_flights <= flights_.size()) return;
  flights_.resize(num_flights);
  prev_geofence_.resize(num_flights, 0);
  los_stamp_.resize(num_flights, 0);
  degree_stamp_.resize(num_flights, 0);
  degree_.resize(num_flights, 0);
}

void SeparationMetrics::CloseLossEvent(const PairState& s) {
  if ((s.flags & encounter_flag::kLoss) != 0) closed_severity_sum_ += s.peak_severity;
}

void SeparationMetrics::Step(std::span<const PairEncounter> encounters, double dt_s,
                             std::span<const std::uint8_t> outside_geofence) {
  std::size_t needed = outside_geofence.size();
  for (const PairEncounter& e : encounters) {
    needed = std::max(needed, static_cast<std::size_t>(std::max(e.i, e.j)) + 1);
  }
  Reserve(needed);

  const double dt = (std::isfinite(dt_s) && dt_s > 0.0) ? dt_s : 0.0;
  ++run_.steps;
  run_.time_s += dt;
  const auto stamp = static_cast<std::uint64_t>(run_.steps);

  cur_.clear();
  std::size_t p = 0;
  [[maybe_unused]] std::uint64_t last_key = 0;
  for (std::size_t n = 0; n < encounters.size(); ++n) {
    const PairEncounter& e = encounters[n];
    assert(e.i >= 0 && e.i < e.j);
    const std::uint64_t key = PairKey(e.i, e.j);
    assert(n == 0 || key > last_key);
    last_key = key;
    // Pairs of the previous step that are absent now have ended all their events.
    while (p < prev_.size() && prev_[p].key < key) CloseLossEvent(prev_[p++]);
    PairState state{key, e.flags, 0.0};
    std::uint8_t before = 0;
    if (p < prev_.size() && prev_[p].key == key) {
      before = prev_[p].flags;
      state.peak_severity = prev_[p].peak_severity;
      ++p;
    }
    const std::uint8_t entered = e.flags & static_cast<std::uint8_t>(~before);
    FlightMetrics& a = flights_[static_cast<std::size_t>(e.i)];
    FlightMetrics& b = flights_[static_cast<std::size_t>(e.j)];
    if (e.conflict()) {
      for (const std::int32_t f : {e.i, e.j}) {
        const auto fi = static_cast<std::size_t>(f);
        if (degree_stamp_[fi] != stamp) {
          degree_stamp_[fi] = stamp;
          degree_[fi] = 0;
        }
        flights_[fi].max_conflict_degree =
            std::max(flights_[fi].max_conflict_degree, ++degree_[fi]);
      }
    }
    if ((entered & encounter_flag::kConflict) != 0) {
      ++run_.conflicts;
      ++a.conflicts;
      ++b.conflicts;
    }
    if ((entered & encounter_flag::kLoss) != 0) {
      ++run_.loss_events;
      ++a.loss_events;
      ++b.loss_events;
    }
    if ((entered & encounter_flag::kNmac) != 0) {
      ++run_.nmac_events;
      ++a.nmac_events;
      ++b.nmac_events;
    }
    if ((entered & encounter_flag::kCollision) != 0) {
      ++run_.collisions;
      ++a.collisions;
      ++b.collisions;
    }
    if (e.loss()) {
      const double sev = e.severity;
      state.peak_severity =
          (before & encounter_flag::kLoss) != 0 ? std::max(state.peak_severity, sev) : sev;
      run_.los_pair_time_s += dt;
      run_.max_severity = std::max(run_.max_severity, sev);
      a.max_severity = std::max(a.max_severity, sev);
      b.max_severity = std::max(b.max_severity, sev);
      for (const std::int32_t f : {e.i, e.j}) {
        const auto fi = static_cast<std::size_t>(f);
        if (los_stamp_[fi] != stamp) {
          los_stamp_[fi] = stamp;
          flights_[fi].los_time_s += dt;
        }
      }
    } else {
      // LoS ended while the pair is still in conflict (or never started).
      if ((before & encounter_flag::kLoss) != 0) {
        CloseLossEvent(PairState{key, before, state.peak_severity});
      }
      state.peak_severity = 0.0;
    }
    if (e.flags != 0) cur_.push_back(state);
  }
  while (p < prev_.size()) CloseLossEvent(prev_[p++]);
  prev_.swap(cur_);

  for (std::size_t f = 0; f < outside_geofence.size(); ++f) {
    const std::uint8_t on = outside_geofence[f] != 0 ? 1 : 0;
    if (on != 0) {
      if (prev_geofence_[f] == 0) ++flights_[f].geofence_violations;
      flights_[f].geofence_time_s += dt;
    }
    prev_geofence_[f] = on;
  }
}

void SeparationMetrics::AddGeofenceViolations(std::size_t flight, int count) {
  if (count <= 0) return;
  Reserve(flight + 1);
  flights_[flight].geofence_violations += count;
}

void SeparationMetrics::EndFlight(std::size_t flight, const FlightResult& result) {
  Reserve(flight + 1);
  FlightMetrics& f = flights_[flight];
  f.ended = true;
  f.reached_goal = result.reached_goal;
  f.flown_length_m = result.flown_length_m;
  f.nominal_length_m = result.nominal_length_m;
  f.nominal_time_s = result.nominal_time_s;
  f.path_efficiency = (std::isfinite(result.nominal_length_m) && result.nominal_length_m > 0.0)
                          ? result.flown_length_m / result.nominal_length_m
                          : kNaN;
  f.delay_s = result.flight_time_s - result.nominal_time_s;
}

RunMetrics SeparationMetrics::Summary() const {
  RunMetrics m = run_;
  double severity_sum = closed_severity_sum_;
  for (const PairState& s : prev_) {
    if ((s.flags & encounter_flag::kLoss) != 0) severity_sum += s.peak_severity;
  }
  m.mean_severity = m.loss_events > 0 ? severity_sum / static_cast<double>(m.loss_events) : 0.0;
  m.intrusion_prevention_rate =
      m.conflicts > 0 ? 1.0 - static_cast<double>(m.loss_events) / static_cast<double>(m.conflicts)
                      : 1.0;
  m.flights = static_cast<std::int64_t>(flights_.size());
  GoalFlightMeans goal;
  for (const FlightMetrics& f : flights_) {
    m.geofence_violations += f.geofence_violations;
    m.los_flight_time_s += f.los_time_s;
    if (f.conflicts > 0) ++m.conflict_flights;
    if (f.max_conflict_degree >= 2) ++m.multi_conflict_flights;
    if (!f.ended) continue;
    ++m.flights_ended;
    if (!f.reached_goal) continue;
    ++m.goals_reached;
    goal.add(f.path_efficiency, f.delay_s, f.nominal_time_s);
  }
  m.goal_rate = m.flights_ended > 0
                    ? static_cast<double>(m.goals_reached) / static_cast<double>(m.flights_ended)
                    : 0.0;
  m.mean_path_efficiency = goal.pathEfficiency();
  m.mean_delay_s = goal.delay();
  m.mean_nominal_time_s = goal.nominalTime();
  return m;
}

EventTotals SeparationMetrics::Totals() const {
  return {run_.steps,       run_.collisions, run_.nmac_events,
          run_.loss_events, run_.conflicts,  run_.los_pair_time_s};
}

FlightGroupTotals SeparationMetrics::GroupTotals(std::span<const std::uint8_t> member) const {
  FlightGroupTotals t;
  const std::size_t n = std::min(member.size(), flights_.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (member[i] == 0) continue;
    const FlightMetrics& f = flights_[i];
    ++t.flights;
    t.flights_ended += f.ended ? 1 : 0;
    t.goals_reached += f.ended && f.reached_goal ? 1 : 0;
    t.collisions += f.collisions;
    t.nmac_events += f.nmac_events;
    t.loss_events += f.loss_events;
    t.los_time_s += f.los_time_s;
  }
  return t;
}

}  // namespace utm
