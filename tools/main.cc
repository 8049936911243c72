// `utm`: the UTM corridor simulator's command-line program.
#include <CLI/CLI.hpp>
#include <iostream>

#include "tools/commands.h"
#include "tools/provenance.h"

int main(int argc, char** argv) {
  CLI::App app{
      "utm - UAS traffic management corridor simulator with learned, explainable collision "
      "avoidance (SUMO-style)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "utm 0.1.0");
  int exit_code = utm::tools::kExitOk;
  utm::tools::addValidateCommand(app, exit_code);
  utm::tools::addRunCommand(app, exit_code);
  utm::tools::addTrainCommand(app, exit_code);
  utm::tools::addEvaluateCommand(app, exit_code);
  utm::tools::addExploitCommand(app, exit_code);
  utm::tools::addBenchCommand(app, exit_code);
  utm::tools::addExplainCommand(app, exit_code);
  utm::tools::addServeCommand(app, exit_code);
  utm::tools::addCosimCommand(app, exit_code);
  utm::tools::addFleetBenchCommand(app, exit_code);
  utm::tools::addSweepCommand(app, exit_code);
  utm::tools::addRegressCommand(app, exit_code);
  utm::tools::addGenerateCorridorCommand(app, exit_code);
  utm::tools::addShieldCommand(app, exit_code);
  utm::tools::addViewCommand(app, exit_code);
  utm::tools::setCommandLine(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : utm::tools::kExitBadInput;
  }
  return exit_code;
}
