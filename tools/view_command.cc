// `utm view INPUT -o OUT.html [--scenario FILE | --corridor FILE] [--density N] [--seed K]
// [--controller NAME] [--stride N]`: writes the 3-D replay page (tools/viewer, docs/viewer.md)
// of an FCD file (utm run / utm serve --fcd-output, --fcd-explain decisions included; the
// scene from --scenario / --corridor) or of one run of a sweep folder (re-flown).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "scenarios/scenario_error.h"
#include "tools/commands.h"
#include "tools/kind_hint.h"
#include "tools/viewer/fcd_reader.h"
#include "tools/viewer/replay_conflicts.h"
#include "tools/viewer/replay_scene.h"
#include "tools/viewer/sweep_replay.h"
#include "tools/viewer/swept_contacts.h"
#include "tools/viewer/view_page.h"

namespace utm::tools {

namespace {

namespace fs = std::filesystem;

struct ViewOptions {
  std::string input;
  std::string output;
  std::string scenario;
  std::string corridor;
  viewer::SweepRunChoice run;
  int stride = 0;
};

int view(const ViewOptions& o) {
  if (!o.scenario.empty() && !o.corridor.empty()) {
    std::cerr << "utm view: error: give --scenario or --corridor, not both\n";
    return kExitBadInput;
  }
  const std::string scene = !o.scenario.empty() ? o.scenario : o.corridor;
  viewer::Replay replay;
  try {
    if (fs::is_directory(o.input)) {
      if (!scene.empty()) {
        std::cerr << "utm view: error: a sweep folder brings its own corridor (no --scenario "
                     "or --corridor)\n";
        return kExitBadInput;
      }
      replay = viewer::replaySweepRun(o.input, o.run);
    } else {
      replay = viewer::readFcd(o.input);
      if (!scene.empty()) viewer::attachScene(replay, scene);
      viewer::addSweptContacts(replay);  // with the scene's collision radius
    }
  } catch (const scenario::ScenarioError& e) {
    std::cerr << loadErrorMessage(e) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  const std::optional<fs::path> bundle_path = viewer::locateViewerBundle();
  if (!bundle_path) {
    std::cerr << "utm view: error: the viewer bundle (viewer/viewer.js) is missing: install "
                 "node and npm, run `npm ci` in tools/viewer (tools/install-deps.sh does both) "
                 "and build again, or set UTM_VIEWER_BUNDLE\n";
    return kExitFailure;
  }
  const viewer::ReplayConflicts conflicts = viewer::detectReplayConflicts(replay);
  const int stride = o.stride > 0 ? o.stride : viewer::autoStride(replay);
  std::ifstream in(*bundle_path, std::ios::binary);
  std::stringstream bundle;
  bundle << in.rdbuf();
  if (!in) {
    std::cerr << bundle_path->string() << ": error: cannot read the viewer bundle\n";
    return kExitFailure;
  }
  std::ofstream out(o.output, std::ios::binary);
  out << viewer::viewerPage(replay, conflicts, bundle.str(), stride);
  out.close();
  if (!out) {
    std::cerr << o.output << ": error: cannot write the page\n";
    return kExitFailure;
  }
  std::cout << "wrote " << o.output << ": " << replay.drones.size() << " drones, "
            << replay.frames.size() << " steps (page stride " << stride << "), "
            << conflicts.loss_events << " LoS, " << conflicts.nmac_events << " NMAC, "
            << conflicts.collisions << " collisions\n";
  return kExitOk;
}

}  // namespace

void addViewCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ViewOptions>();
  auto* cmd = app.add_subcommand(
      "view", "Write a self-contained HTML page replaying a run in 3-D (docs/viewer.md)");
  cmd->add_option("INPUT", o->input, "FCD file (utm run/serve --fcd-output) or sweep folder")
      ->required();
  cmd->add_option("-o,--output", o->output, "HTML page to write")->required();
  cmd->add_option("--scenario", o->scenario,
                  "FCD input: the scenario or corridor file it flew (airspace, buildings)");
  cmd->add_option("--corridor", o->corridor, "FCD input: the corridor file it flew (same)");
  cmd->add_option("--density", o->run.density,
                  "sweep input: flights of the run to replay (default: the smallest density)");
  cmd->add_option("--seed", o->run.seed, "sweep input: seed index of the run")
      ->capture_default_str();
  cmd->add_option("--controller", o->run.controller,
                  "sweep input: controller of the run (default: hero when swept)");
  cmd->add_option("--stride", o->stride,
                  "keep every N-th step in the page (default: as needed for at most 400,000 "
                  "positions)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o, &exit_code] { exit_code = view(*o); });
}

}  // namespace utm::tools
