// One run to replay in the `utm view` page: the drones, their positions at every recorded time
// and, when known, the scene they fly in (airspace, buildings, corridor tube) and the decisions
// of explained (--fcd-explain) drones. Filled from an FCD file (fcd_reader.h) or by re-flying a
// sweep run (sweep_replay.h); read by replay_conflicts.h and view_page.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "utm/conflict_detector.h"
#include "utm/geometry.h"
#include "utm/polyline_tube.h"

namespace utm::viewer {

/// A drone of the run.
struct ReplayDrone {
  std::string id;    ///< FCD vehicle id (unique in the run)
  std::string kind;  ///< colour class: hero, friend, adversary, cooperative, noncooperative,
                     ///< interceptor (other names are drawn in a neutral colour)
};

/// The decision an explained drone took at a frame (`utm run --fcd-explain`). Indices refer to
/// Replay::explain_actions and Replay::explain_features.
struct ReplayDecision {
  int drone = 0;              ///< index into Replay::drones
  int action = 0;             ///< index into explain_actions
  std::vector<int> features;  ///< up to three indices into explain_features, most salient first
};

/// A collision found in the step that ended at a frame by the swept test of utm::step, which can
/// catch pairs whose end-of-step positions are apart: the engine's utm::Contact for re-flown
/// runs, swept_contacts.h between consecutive records for FCD input.
struct ReplayContact {
  int i = 0;  ///< drone indices, i < j
  int j = 0;
  Vec3 where = Vec3::Zero();  ///< midpoint of the two drones at the end of the step [m]
};

/// The drones flying at one time.
struct ReplayFrame {
  double time = 0.0;                      ///< simulation time [s], increasing over frames
  std::vector<int> drone;                 ///< indices into Replay::drones, ascending
  std::vector<Vec3> pos;                  ///< world position of each, x east / y north / z up [m]
  std::vector<ReplayDecision> decisions;  ///< explained decisions at this time (may be empty)
  std::vector<ReplayContact> contacts;    ///< collisions inside the step that ended here
};

/// The whole run.
struct Replay {
  std::string title;   ///< shown as the page title
  std::string source;  ///< what it was made from (file or sweep folder and run)
  std::vector<ReplayDrone> drones;
  std::vector<ReplayFrame> frames;            ///< at least one when loaded
  std::vector<std::string> explain_actions;   ///< action names of decisions (empty: none)
  std::vector<std::string> explain_features;  ///< feature names of decisions
  std::optional<Aabb> airspace;               ///< flyable volume [m], when a scene file was given
  std::vector<Obstacle> obstacles;            ///< buildings [m]
  std::optional<PolylineTube> tube;           ///< polyline-tube corridor volume
  ConflictParams zones;                       ///< separation thresholds used for the events
  /// Per drone, its formation partner (index into drones) or -1; empty: none. A pair of
  /// partners flies inside each other's protected zone by design: like utm::FleetSim's metrics,
  /// the events leave it out unless it collides.
  std::vector<int> partner;
};

}  // namespace utm::viewer
