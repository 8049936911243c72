// Loading a co-simulation scenario (tools/interop/cosim/cosim.proto, text format): the UTM scenario
// it names, compiled to a World with controllers, and its deliveries resolved against it.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "policy/controller.h"
#include "tools/interop/cosim/cosim.pb.h"
#include "tools/interop/cosim/delivery_cosim.h"
#include "utm/world.h"

namespace utm::cosim {

/// A loaded co-simulation scenario.
struct CosimSetup {
  proto::CosimScenario spec;           ///< the file as parsed
  std::filesystem::path utm_scenario;  ///< resolved UTM scenario path
  std::filesystem::path sumo_cfg;      ///< resolved default .sumocfg ("" if none)
  World world;                         ///< compiled UTM scenario
  std::vector<std::unique_ptr<policy::Controller>> controllers;  ///< one per drone
  std::vector<DeliverySpec> deliveries;                          ///< resolved deliveries
};

/// Most `delivery` entries of one co-simulation file.
inline constexpr int kMaxDeliveries = 1000;

/// Reads and checks `file` with the scenario loaders' rules (scenarios/text_diagnostics.h: size
/// cap, devices refused, clean UTF-8 names, finite numbers within +-1e6), then loads and builds
/// the UTM scenario it names. Throws scenario::ScenarioError, located at `FILE:LINE:COL` of the
/// offending field: a syntax error; more than kMaxDeliveries deliveries; a missing utm_scenario,
/// vehicle or drone; a negative launch_time_s or dwell_s; a drone that is not a FRIEND agent of
/// the UTM scenario; and the UTM scenario's own errors (located in that file).
CosimSetup loadCosimScenario(const std::filesystem::path& file);

}  // namespace utm::cosim
