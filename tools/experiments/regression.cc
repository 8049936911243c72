#include "tools/experiments/regression.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "policy/controller_factory.h"
#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/file_kind.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tools/experiments/checksum.h"

namespace utm::experiments {

namespace fs = std::filesystem;

namespace {

double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

// Checkpoint path as the golden names it: relative to the case's folder when possible.
std::string goldenPath(const fs::path& checkpoint, const fs::path& case_file) {
  const fs::path rel = checkpoint.lexically_relative(case_file.parent_path());
  return rel.empty() ? checkpoint.string() : rel.generic_string();
}

std::map<std::string, std::string> checkpointsOf(const scenario::Scenario& s,
                                                 const fs::path& file) {
  std::map<std::string, std::string> out;
  for (const auto& agent : s.agent()) {
    if (!agent.controller().has_policy()) continue;
    const fs::path ck = agent.controller().policy().checkpoint();
    out.emplace(goldenPath(ck, file), fileChecksum(ck));
  }
  return out;
}

CaseRun runThreeAgent(const fs::path& file) {
  const scenario::Scenario s = scenario::loadScenario(file);
  World world = scenario::buildWorld(s, file.string());
  auto owned = policy::makeControllers(s, world);
  const auto ctrls = policy::rawPointers(owned);
  if (s.has_encounters()) {
    world = *scenario::EncounterGenerator(s, world, file.string()).generate(world.seed);
  }
  const policy::EpisodeSummary e = policy::runEpisode(world, ctrls, world.seed);
  CaseRun run;
  run.metrics = {{"outcome", static_cast<double>(e.outcome)},
                 {"collision_kind", static_cast<double>(e.collision)},
                 {"steps", double(e.steps)},
                 {"min_sep_adversary", finiteOr(e.min_sep_adversary, -1.0)},
                 {"min_sep_friend", finiteOr(e.min_sep_friend, -1.0)},
                 {"geofence_hits", double(e.geofence_hits)},
                 {"passes", double(e.passes)},
                 {"engaged", e.engaged ? 1.0 : 0.0},
                 {"hero_flown_m", e.hero_flown}};
  run.checkpoints = checkpointsOf(s, file);
  // The paper's Phase 1 geometry (no obstacles, as scenarios/stock/phase1.pbtxt) flown by the
  // scripted route followers.
  if (s.phase() == scenario::PHASE1_GOAL_SEEKING && s.obstacle_size() == 0 &&
      !s.has_octomap_file() && run.checkpoints.empty()) {
    run.invariants.push_back(checkPhase1Landing(e));
  }
  return run;
}

CaseRun runCorridor(const fs::path& file) {
  const scenario::CorridorScenario c = scenario::loadCorridor(file);
  const Fleet fleet = scenario::buildCorridorFleet(c, c.seed(), {}, file.string());
  CaseRun run;
  run.metrics["drones"] = fleet.size();
  std::vector<PartnerCollision> partner_collisions;
  std::map<policy::AvoidanceMode, int> collisions;
  for (const auto mode : {policy::AvoidanceMode::kMvp, policy::AvoidanceMode::kNone}) {
    const std::string name = policy::avoidanceModeName(mode);
    // Collision flags of the detector's pairs at every step (formation pairs included).
    const policy::FleetStepHook hook = [&](const FleetSim& sim, const policy::FleetController&) {
      for (const PairEncounter& e : sim.encounters()) {
        if (e.collision() && fleet.partner[e.i] == e.j) {
          partner_collisions.push_back({name, sim.state().step, e.i, e.j});
        }
      }
    };
    // Scripted interceptors (pursuit), so that goldens never depend on retrained policies.
    const policy::FleetRunResult r =
        policy::runFleet(fleet, mode, nullptr, deriveSeed(c.seed(), 0), hook, DetectionMode::kGrid,
                         policy::InterceptorMode::kPursuit);
    const RunMetrics& m = r.metrics;
    collisions[mode] = m.collisions;
    const std::string p = name + ".";
    run.metrics[p + "steps"] = r.steps;
    run.metrics[p + "peak_airborne"] = r.peak_airborne;
    run.metrics[p + "collisions"] = double(m.collisions);
    run.metrics[p + "nmac_events"] = double(m.nmac_events);
    run.metrics[p + "loss_events"] = double(m.loss_events);
    run.metrics[p + "conflicts"] = double(m.conflicts);
    run.metrics[p + "los_pair_time_s"] = m.los_pair_time_s;
    run.metrics[p + "max_severity"] = m.max_severity;
    run.metrics[p + "mean_severity"] = m.mean_severity;
    run.metrics[p + "intrusion_prevention_rate"] = m.intrusion_prevention_rate;
    run.metrics[p + "geofence_violations"] = double(m.geofence_violations);
    run.metrics[p + "goals_reached"] = double(m.goals_reached);
    run.metrics[p + "goal_rate"] = m.goal_rate;
    run.metrics[p + "mean_path_efficiency"] = finiteOr(m.mean_path_efficiency, -1.0);
    run.metrics[p + "mean_delay_s"] = finiteOr(m.mean_delay_s, -1.0);
  }
  run.invariants.push_back(checkPartnersClear(partner_collisions));
  run.invariants.push_back(checkMvpNotWorse(collisions[policy::AvoidanceMode::kMvp],
                                            collisions[policy::AvoidanceMode::kNone]));
  return run;
}

// Empty when `golden` was written for the checkpoints on disk, else what differs.
std::string staleness(const Golden& golden, const std::map<std::string, std::string>& now) {
  for (const auto& [path, sum] : now) {
    const auto it = golden.checkpoints.find(path);
    if (it == golden.checkpoints.end()) return "golden has no checksum of " + path;
    if (it->second != sum) {
      return fmt::format("checkpoint {} changed (golden {}, on disk {})", path, it->second, sum);
    }
  }
  for (const auto& [path, sum] : golden.checkpoints) {
    if (!now.contains(path)) return "the case no longer flies " + path;
  }
  return {};
}

}  // namespace

bool isCorridorCase(const fs::path& file) {
  return scenario::decideFileKindOfFile(file).kind == scenario::FileKind::kCorridor;
}

std::map<std::string, std::string> caseCheckpoints(const fs::path& file) {
  if (isCorridorCase(file)) return {};
  return checkpointsOf(scenario::loadScenario(file), file);
}

std::map<std::string, std::string> caseInputs(const fs::path& file) {
  if (isCorridorCase(file)) return {};
  const scenario::Scenario s = scenario::loadScenario(file);
  std::map<std::string, std::string> out = checkpointsOf(s, file);
  if (!s.octomap_file().empty()) {
    out.emplace(goldenPath(s.octomap_file(), file), fileChecksum(s.octomap_file()));
  }
  return out;
}

CaseRun runCase(const fs::path& file) {
  return isCorridorCase(file) ? runCorridor(file) : runThreeAgent(file);
}

const char* caseStatusName(CaseStatus s) {
  switch (s) {
    case CaseStatus::kPass:
      return "PASS";
    case CaseStatus::kFail:
      return "FAIL";
    case CaseStatus::kNew:
      return "NEW";
    case CaseStatus::kStale:
      return "STALE";
    case CaseStatus::kUpdate:
      return "UPDATE";
    case CaseStatus::kError:
      return "ERROR";
  }
  return "?";
}

std::vector<fs::path> caseFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".pbtxt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

// Runs one case and returns its result lines (the case's, then its invariants').
std::vector<CaseReport> runCaseLines(const RegressionOptions& o, const fs::path& file) {
  const std::string name = file.filename().string();
  const std::string stem = name.substr(0, name.size() - 6);  // drop ".pbtxt"
  const fs::path golden_file = file.parent_path() / (stem + ".golden.json");
  const bool have_golden = fs::exists(golden_file);
  const auto t0 = std::chrono::steady_clock::now();
  CaseRun run;
  Golden golden;
  try {
    if (!o.update && have_golden) {
      golden = readGolden(golden_file);
      const std::string stale = staleness(golden, caseCheckpoints(file));
      if (!stale.empty()) {
        return {{stem, CaseStatus::kStale, 0,
                 stale + "; regenerate with `utm regress " + o.dir.string() +
                     " --update --reason TEXT`"}};
      }
    }
    run = runCase(file);
  } catch (const std::exception& e) {
    return {{stem, CaseStatus::kError, 0, e.what()}};
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<CaseReport> lines;
  if (o.update) {
    Golden written;
    written.scenario = name;
    written.metrics = run.metrics;
    written.checkpoints = run.checkpoints;
    written.provenance = o.provenance;
    writeGolden(golden_file, written);
    lines.push_back(
        {stem, CaseStatus::kUpdate, secs, fmt::format("{} metrics written", run.metrics.size())});
  } else if (!have_golden) {
    lines.push_back(
        {stem, CaseStatus::kNew, secs, "no golden file " + golden_file.filename().string()});
  } else {
    const MetricComparison c = compareMetrics(golden, run.metrics);
    std::string detail = c.moved ? c.first : fmt::format("{} metrics", run.metrics.size());
    if (c.moved > 1) detail += fmt::format(" (+{} more)", c.moved - 1);
    lines.push_back({stem, c.moved ? CaseStatus::kFail : CaseStatus::kPass, secs, detail});
  }
  for (const InvariantCheck& inv : run.invariants) {
    lines.push_back(
        {stem + "/" + inv.name, inv.pass ? CaseStatus::kPass : CaseStatus::kFail, 0, inv.detail});
  }
  return lines;
}

}  // namespace

RegressionSummary runRegression(const RegressionOptions& o,
                                const std::function<void(const CaseReport&)>& report) {
  if (o.update && o.provenance.reason.empty()) {
    throw std::invalid_argument("--update needs a reason (why the goldens change)");
  }
  const std::vector<fs::path> files = caseFiles(o.dir);
  if (files.empty()) throw std::invalid_argument("no .pbtxt files in " + o.dir.string());
  RegressionSummary sum;
  sum.cases = static_cast<int>(files.size());
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    std::optional<std::vector<CaseReport>> lines;
    if (o.store.find) lines = o.store.find(name);
    if (!lines) {
      lines = runCaseLines(o, file);
      if (o.store.save) o.store.save(name, *lines);
    }
    for (const CaseReport& r : *lines) {
      report(r);
      sum.failed += r.status == CaseStatus::kFail || r.status == CaseStatus::kNew ||
                            r.status == CaseStatus::kError
                        ? 1
                        : 0;
      sum.stale += r.status == CaseStatus::kStale ? 1 : 0;
    }
  }
  return sum;
}

}  // namespace utm::experiments
