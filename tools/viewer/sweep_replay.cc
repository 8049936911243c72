#include "tools/viewer/sweep_replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "policy/actor.h"
#include "policy/checkpoint.h"
#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tools/experiments/json_format_version.h"
#include "tools/experiments/role_checkpoint.h"
#include "tools/experiments/sweep.h"
#include "tools/viewer/fcd_reader.h"
#include "utm/rng.h"

namespace utm::viewer {

namespace fs = std::filesystem;

Replay replaySweepRun(const std::string& dir, const SweepRunChoice& choice) {
  const std::string json_path = (fs::path(dir) / "sweep.json").string();
  std::ifstream in(json_path);
  if (!in) throw ViewInputError(dir, 0, 0, "not a sweep folder: no readable sweep.json in it");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json sweep;
  try {
    sweep = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw ViewInputError(json_path, 0, 0, fmt::format("not valid JSON ({})", e.what()));
  }
  if (const auto p = experiments::findFormatVersionProblem(sweep, text.str(),
                                                           experiments::kSweepFormatVersion)) {
    throw ViewInputError(json_path, p->line, p->column, p->detail);
  }
  if (!sweep.is_object() || !sweep.contains("corridor") || !sweep["corridor"].is_string() ||
      !sweep.contains("runs") || !sweep["runs"].is_array()) {
    throw ViewInputError(json_path, 0, 0, "not a utm sweep result (no corridor or runs)");
  }
  std::set<int> densities;
  std::vector<std::string> controllers;
  int seeds = 0;
  for (const nlohmann::json& run : sweep["runs"]) {
    densities.insert(run.value("density", 0));
    seeds = std::max(seeds, run.value("seed", 0) + 1);
    const std::string c = run.value("controller", "");
    if (std::find(controllers.begin(), controllers.end(), c) == controllers.end()) {
      controllers.push_back(c);
    }
  }
  if (densities.empty()) throw ViewInputError(json_path, 0, 0, "the sweep has no runs");
  const int density = choice.density > 0 ? choice.density : *densities.begin();
  if (densities.count(density) == 0) {
    throw ViewInputError(json_path, 0, 0,
                         fmt::format("--density {}: the sweep ran densities {}", density,
                                     fmt::join(densities, ", ")));
  }
  if (choice.seed < 0 || choice.seed >= seeds) {
    throw ViewInputError(
        json_path, 0, 0,
        fmt::format("--seed {}: the sweep ran seed indices 0..{}", choice.seed, seeds - 1));
  }
  std::string controller = choice.controller;
  if (controller.empty()) {
    const bool hero =
        std::find(controllers.begin(), controllers.end(), "hero") != controllers.end();
    controller = hero ? "hero" : controllers.front();
  }
  if (std::find(controllers.begin(), controllers.end(), controller) == controllers.end()) {
    throw ViewInputError(
        json_path, 0, 0,
        fmt::format("--controller {}: the sweep ran {}", controller, fmt::join(controllers, ", ")));
  }
  const policy::AvoidanceMode mode = policy::parseAvoidanceMode(controller);

  const std::string corridor_path = sweep["corridor"].get<std::string>();
  if (!fs::exists(corridor_path)) {
    throw ViewInputError(json_path, 0, 0,
                         fmt::format("the sweep's corridor {} is not there (a relative path is "
                                     "relative to the folder utm sweep ran in: run utm view there)",
                                     corridor_path));
  }
  const std::string hero_path = sweep.value("policy", "");
  const std::string adversary_path = sweep.value("adversary_policy", "");
  const policy::InterceptorMode interceptors =
      policy::parseInterceptorMode(sweep.value("interceptors", "policy"));
  std::unique_ptr<policy::Actor> hero;
  if (mode == policy::AvoidanceMode::kHero) {
    const policy::Checkpoint ck = experiments::loadRoleCheckpoint(
        hero_path, policy::PolicyRole::kHero, "Hero", "the sweep's --policy");
    hero = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
  }
  std::unique_ptr<policy::FleetActor> fleet_policy;
  if (policy::fleetPolicyMode(mode)) {
    const policy::Checkpoint ck = experiments::loadFleetCheckpoint(sweep.value("fleet_policy", ""),
                                                                   "the sweep's --fleet-policy");
    fleet_policy = std::make_unique<policy::FleetActor>(*ck.set_policy, ck.normalizer);
  }
  std::unique_ptr<policy::Actor> adversary;
  if (interceptors == policy::InterceptorMode::kPolicy) {
    const policy::Checkpoint ck =
        experiments::loadRoleCheckpoint(adversary_path, policy::PolicyRole::kAdversary, "Adversary",
                                        "the sweep's --adversary-policy");
    adversary = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
  }
  const scenario::CorridorScenario corridor = scenario::loadCorridor(corridor_path);
  scenario::CorridorOptions co;
  co.flights = density;
  const Fleet fleet =
      scenario::buildCorridorFleet(corridor, corridor.seed() + choice.seed, co, corridor_path);

  Replay r;
  r.title = fmt::format("{}: {} flights, seed {}, {}", fs::path(corridor_path).stem().string(),
                        density, choice.seed, controller);
  r.source = fmt::format("{} (re-flown run of {})", dir, corridor_path);
  for (int i = 0; i < fleet.size(); ++i) {
    r.drones.push_back({fleet.world.agents[i].id, flightKindName(fleet.kind[i])});
  }
  r.airspace = fleet.world.airspace;
  r.obstacles = fleet.world.obstacles;
  r.tube = fleet.tube;
  r.zones = fleet.conflict;
  r.partner = fleet.partner;
  const policy::FleetStepHook hook = [&r](const FleetSim& sim, const policy::FleetController&) {
    const SimState& st = sim.state();
    ReplayFrame f;
    f.time = st.time;
    for (int i = 0; i < static_cast<int>(st.pos.size()); ++i) {
      if (!st.flying(i)) continue;
      f.drone.push_back(i);
      f.pos.push_back(st.pos[i]);
    }
    for (const Contact& c : st.contacts) {
      f.contacts.push_back({c.i, c.j, 0.5 * (st.pos[c.i] + st.pos[c.j])});
    }
    r.frames.push_back(std::move(f));
  };
  policy::runFleet(fleet, mode, hero.get(), deriveSeed(corridor.seed(), choice.seed), hook,
                   DetectionMode::kGrid, interceptors, adversary.get(), fleet_policy.get());
  if (r.frames.empty()) throw ViewInputError(json_path, 0, 0, "the re-flown run has no steps");
  return r;
}

}  // namespace utm::viewer
