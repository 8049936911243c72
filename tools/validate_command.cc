// `utm validate FILE...`: every kind of scenario file (scenarios/file_kind.h), decided from its
// content, is loaded and built as the command that runs it would, short of simulating:
//   three-agent scenario: the World (`utm run`): every route planned, the clearance map and
//   OctoMap file, every policy checkpoint loaded, the controllers and generated encounters;
//   corridor scenario: the fleet from the file's seed and demand (`utm sweep`, `utm regress`);
//   co-simulation scenario: its UTM scenario, controllers and deliveries (`utm cosim`).
// Prints `FILE: ok (KIND, ...)` per good file and one located error per bad one (exit 2).
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/file_kind.h"
#include "tools/commands.h"
#include "tools/loaded_scenario.h"

#ifdef UTM_HAVE_COSIM
#include "tools/interop/cosim/cosim_scenario.h"
#endif

namespace utm::tools {
namespace {

// Loads and builds `file` of kind `kind`; returns what the ok line says after the kind.
std::string check(const std::string& file, scenario::FileKind kind) {
  switch (kind) {
    case scenario::FileKind::kThreeAgent: {
      const LoadedScenario l = loadScenarioForSimulation(file);
      return std::to_string(l.world.size()) + " agents, " +
             std::to_string(l.world.obstacles.size()) + " obstacles" +
             (l.encounters ? ", generated encounters" : "");
    }
    case scenario::FileKind::kCorridor: {
      const scenario::CorridorScenario c = scenario::loadCorridor(file);
      const Fleet fleet = scenario::buildCorridorFleet(c, c.seed(), {}, file);
      int flights = 0;
      for (int i = 0; i < fleet.size(); ++i) flights += fleet.isFlight(i) ? 1 : 0;
      return std::to_string(flights) + " flights, " + std::to_string(fleet.size() - flights) +
             " interceptors";
    }
    case scenario::FileKind::kCosim: {
#ifdef UTM_HAVE_COSIM
      const cosim::CosimSetup setup = cosim::loadCosimScenario(file);
      return std::to_string(setup.deliveries.size()) + " deliveries, " +
             std::to_string(setup.world.size()) + " agents in " + setup.utm_scenario.string();
#else
      throw std::runtime_error(
          "a co-simulation scenario: this utm was built without SUMO's libtraci, so it cannot "
          "check one");
#endif
    }
  }
  return "";
}

}  // namespace

void addValidateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "validate",
      "Check scenario files of every kind (three-agent, corridor, co-simulation): syntax, values, "
      "and that every route can be planned");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("FILE", *files, "Scenario files (.pbtxt)")->required();
  cmd->callback([files, &exit_code] {
    for (const std::string& file : *files) {
      try {
        const scenario::FileKind kind = scenario::decideFileKindOfFile(file).kind;
        const std::string summary = check(file, kind);
        std::cout << file << ": ok (" << scenario::fileKindName(kind) << ", " << summary << ")\n";
      } catch (const scenario::ScenarioError& e) {
        std::cerr << e.what() << "\n";
        exit_code = kExitBadInput;
      } catch (const std::exception& e) {
        // The co-simulation loader's messages already start with the file name.
        const std::string what = e.what();
        if (what.rfind(file + ":", 0) != 0) std::cerr << file << ": error: ";
        std::cerr << what << "\n";
        exit_code = kExitBadInput;
      }
    }
  });
}

}  // namespace utm::tools
