// Generates the traffic of a corridor file for one seed and flies it with Modified Voltage
// Potential conflict resolution (BlueSky's MVP), then prints the run's separation metrics.
//   corridor_fleet CORRIDOR.pbtxt [FLIGHTS] [SEED]
// FLIGHTS > 0 replaces the file's demand by that many concurrent flights. Exit code 0, 2 for a
// bad corridor file (its located message on stderr), 1 for other errors.
#include <cstdint>
#include <exception>
#include <iostream>
#include <string>

#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::cerr << "usage: corridor_fleet CORRIDOR.pbtxt [FLIGHTS] [SEED]\n";
    return 2;
  }
  try {
    const utm::scenario::CorridorScenario corridor = utm::scenario::loadCorridor(argv[1]);
    utm::scenario::CorridorOptions options;
    options.flights = argc >= 3 ? std::stoi(argv[2]) : 0;
    const std::uint64_t seed = argc == 4 ? std::stoull(argv[3]) : corridor.seed();
    const utm::Fleet fleet = utm::scenario::buildCorridorFleet(corridor, seed, options, argv[1]);
    const utm::policy::FleetRunResult r =
        utm::policy::runFleet(fleet, utm::policy::AvoidanceMode::kMvp, nullptr, seed);
    const utm::RunMetrics& m = r.metrics;
    std::cout << "corridor " << corridor.name() << " seed " << seed << ": " << r.drones
              << " drones, " << r.steps << " steps, " << m.conflicts << " conflicts, "
              << m.loss_events << " LoS, " << m.nmac_events << " NMAC, " << m.collisions
              << " collisions, goal rate " << m.goal_rate << "\n";
    return 0;
  } catch (const utm::scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "corridor_fleet: " << e.what() << "\n";
    return 1;
  }
}
