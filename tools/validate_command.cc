#include <iostream>
#include <string>
#include <vector>

#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tools/commands.h"

namespace utm::tools {

void addValidateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "validate", "Check scenario files: syntax, values, and that every route can be planned");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("FILE", *files, "Scenario files (.pbtxt)")->required();
  cmd->callback([files, &exit_code] {
    for (const std::string& file : *files) {
      try {
        const scenario::Scenario s = scenario::loadScenario(file);
        const World world = scenario::buildWorld(s, file);
        std::cout << file << ": ok (" << world.size() << " agents, " << world.obstacles.size()
                  << " obstacles)\n";
      } catch (const scenario::ScenarioError& e) {
        std::cerr << e.what() << "\n";
        exit_code = kExitBadInput;
      }
    }
  });
}

}  // namespace utm::tools
