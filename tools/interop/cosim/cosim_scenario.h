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

/// Parses `file`. Throws std::invalid_argument naming the file and the offending value when it
/// cannot be read or parsed (with line:column), names an unknown or non-Friend drone, or has a
/// negative launch time or dwell; scenario::ScenarioError for errors in the UTM scenario.
CosimSetup loadCosimScenario(const std::filesystem::path& file);

}  // namespace utm::cosim
