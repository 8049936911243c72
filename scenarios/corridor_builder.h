// Corridor manager: turns a validated corridor scenario (scenarios/corridor.proto) and a seed
// into a Fleet (utm/fleet_step.h): vertiport-to-vertiport flights with OMPL routes inside the
// corridor box (polyline tubes: routes along the tube's centreline, Fleet::tube set as the
// geofence), staggered departures from the demand, the traffic mix (cooperative Hero+Friend
// formation pairs, non-cooperative flights) and adversarial interceptors spawned to meet flights
// with the three-agent template's geometry. Algorithm and distributions: docs/corridors.md.
#pragma once

#include <cstdint>
#include <string>

#include "scenarios/corridor.pb.h"
#include "utm/fleet_step.h"

namespace utm::scenario {

/// Build-time overrides (sweeps vary the demand without editing the file).
struct CorridorOptions {
  /// > 0: replaces the demand by `concurrent { flights: N }` (keeping the file's departure
  /// window when it has one, else 10 s). <= 0: the file's demand.
  int flights = 0;
};

/// Checks the build's size before any route is planned: at most kMaxFlights flights (the file's
/// demand, or options.flights), and on tube corridors at most kMaxTubeRouteTests route tests
/// (scenarios/input_limits.h). A file's own demand over a bound throws ScenarioError at its
/// demand field (located when `display_name` is the file's path); an options.flights over a
/// bound throws std::invalid_argument naming the count. buildCorridorFleet runs it first;
/// callers that build many fleets (sweeps) run it for every count before the first.
void checkFleetBudget(const CorridorScenario& corridor, const CorridorOptions& options = {},
                      const std::string& display_name = "<corridor>");

/// Generates the fleet. Same (corridor, seed, options) -> identical fleet (routes are planned
/// with seeds derived from `seed`; OMPL is deterministic per seed). `display_name` prefixes
/// errors. Throws ScenarioError when a vertiport-to-vertiport route cannot be planned (tubes: when
/// a flight's route along the centreline passes within half the planning margin of a building).
Fleet buildCorridorFleet(const CorridorScenario& corridor, std::uint64_t seed,
                         const CorridorOptions& options = {},
                         const std::string& display_name = "<corridor>");

}  // namespace utm::scenario
