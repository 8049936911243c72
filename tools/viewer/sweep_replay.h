// A replay of one run of a `utm sweep` output folder. The sweep writes metrics, not
// trajectories; runs are deterministic (same corridor, density, seed and controller -> the same
// flight), so the run is flown again here exactly as the sweep flew it: the fleet of
// scenario::buildCorridorFleet(corridor, file seed + seed index, density) and policy::runFleet
// with the sweep's run seed, policies and interceptor mode (all read from DIR/sweep.json).
#pragma once

#include <string>

#include "tools/viewer/replay.h"

namespace utm::viewer {

/// Which run of the sweep to replay.
struct SweepRunChoice {
  int density = 0;         ///< flights; 0: the sweep's smallest density
  int seed = 0;            ///< seed index in [0, sweep seeds)
  std::string controller;  ///< avoidance mode name; "": hero when swept, else the first swept
};

/// Reads DIR/sweep.json and flies the chosen run, recording every step. Drone kinds are the
/// fleet's flight kinds. Throws ViewInputError (fcd_reader.h) when DIR has no readable
/// sweep.json or the choice names a density, seed or controller the sweep did not run;
/// scenario::ScenarioError and std::exception from loading the corridor and its policies (the
/// Hero, fleet and Adversary checkpoints the sweep names, as the controller needs them).
Replay replaySweepRun(const std::string& dir, const SweepRunChoice& choice);

}  // namespace utm::viewer
