#include "tools/viewer/replay_scene.h"

#include <unordered_map>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/file_kind.h"
#include "scenarios/loader.h"
#include "scenarios/text_diagnostics.h"
#include "scenarios/world_builder.h"
#include "utm/fleet_step.h"

namespace utm::viewer {

void attachScene(Replay& r, const std::string& path) {
  const scenario::FileKindMatch kind = scenario::decideFileKindOfFile(path);
  if (kind.kind == scenario::FileKind::kCorridor) {
    const scenario::CorridorScenario c = scenario::loadCorridor(path);
    const Fleet fleet = scenario::buildCorridorFleet(c, c.seed(), {}, path);
    r.airspace = fleet.world.airspace;
    r.obstacles = fleet.world.obstacles;
    r.tube = fleet.tube;
    r.zones = fleet.conflict;
    std::unordered_map<std::string, int> slot;
    for (int i = 0; i < fleet.size(); ++i) slot.emplace(fleet.world.agents[i].id, i);
    std::unordered_map<std::string, int> drone;
    for (int d = 0; d < static_cast<int>(r.drones.size()); ++d) drone.emplace(r.drones[d].id, d);
    r.partner.assign(r.drones.size(), -1);
    for (int d = 0; d < static_cast<int>(r.drones.size()); ++d) {
      const auto it = slot.find(r.drones[d].id);
      if (it == slot.end()) continue;
      r.drones[d].kind = flightKindName(fleet.kind[it->second]);
      const int p = fleet.partner[it->second];
      if (p < 0) continue;
      const auto q = drone.find(fleet.world.agents[p].id);
      if (q != drone.end()) r.partner[d] = q->second;
    }
    return;
  }
  const scenario::Scenario s = scenario::loadScenario(path);
  World w;
  try {
    w = scenario::buildWorld(s, path);
  } catch (const scenario::ScenarioError& e) {
    throw scenario::locateBuildError(e, scenario::Scenario::descriptor());
  }
  r.airspace = w.airspace;
  r.obstacles = w.obstacles;
  // The template's Friend flies in formation with the Hero (3 m offset).
  if (w.hero >= 0 && w.friend_ >= 0) {
    r.partner.assign(r.drones.size(), -1);
    int hero = -1;
    int friend_ = -1;
    for (int d = 0; d < static_cast<int>(r.drones.size()); ++d) {
      if (r.drones[d].id == w.agents[w.hero].id) hero = d;
      if (r.drones[d].id == w.agents[w.friend_].id) friend_ = d;
    }
    if (hero >= 0 && friend_ >= 0) {
      r.partner[hero] = friend_;
      r.partner[friend_] = hero;
    }
  }
}

}  // namespace utm::viewer
