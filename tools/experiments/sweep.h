// Density sweep of a corridor (docs/corridors.md): every density x seed x controller of one
// corridor file is flown; every run's metrics are kept (SweepResult::runs) and summarised per
// (density, controller) as the mean over seeds with a 95 % Student t interval
// (tools/experiments/confidence_interval.h), with XAI scores of the Hero policy per density.
//
// Metrics per run (sweepMetricNames() lists them in order): SeparationMetrics' whole-run values,
// per flight (per ended flight) and per flight hour (airborne drone-hours) rates, the share of
// conflicting drones in multi-aircraft conflicts, extra path and delay in %, the domino effect
// parameter against the "none" run of the same density and seed (NaN without a "none"
// controller), and the same counts and rates inside the steady-state window
// (tools/experiments/sweep_window.h), prefixed "steady_"; then the rates of the flights the
// controller flies, prefixed "coop_": per ended cooperative flight, the collisions, NMAC and LoS
// events it was in (a pair of cooperative flights counts for both) and its LoS time, and the
// cooperative goal rate. Non-cooperative traffic also collides among itself, which no controller
// can prevent; the coop_ rates leave those events out. Last, for the guarded controllers
// (fleet, hybrid, guard; NaN for the others), guard_override_share: the share of cooperative
// decisions in which the collision guard flew another move than the preferred one.
//
// XAI scores (Hero only, on a deterministic sample of decisions: every 10th step, up to
// xai_samples per run, drones in slot order), computed by the xai/ library as `utm explain`
// does: decision transparency = 1 - mean entropy(pi(.|s)) / ln 6; attribution consistency = mean
// Spearman correlation over the pairs of 5 splits of whole flights of the per-feature mean
// |d logit_a* / d z| (z = the policy's normalised input).
//
// Results are identical at any thread count: every job's inputs depend only on (density, seed,
// controller) and results are stored by job index.
#pragma once

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "policy/controller_parameters.h"
#include "policy/fleet_controller.h"
#include "tools/experiments/confidence_interval.h"
#include "xai/decision.h"

namespace utm::experiments {

struct SweepConfig {
  std::string corridor;        ///< corridor file path (NAME.corridor.pbtxt)
  std::vector<int> densities;  ///< flights per run, each >= 1, at least one
  int seeds = 1;               ///< seeds per density, >= 1 (fleet seed = file seed + s)
  /// Controllers of the cooperative drones; empty means defaultSweepModes().
  std::vector<policy::AvoidanceMode> modes;
  int threads = 1;  ///< parallel runs, >= 1 (results do not depend on it)
  std::string policy = "policy/hero_corridor.ckpt";  ///< Hero checkpoint path (kHero)
  /// Fleet-policy checkpoint (kFleet, kHybrid): a set network of utm train --phase fleet.
  std::string fleet_policy = "policy/hero_fleet.ckpt";
  policy::InterceptorMode interceptors = policy::InterceptorMode::kPolicy;
  /// Adversary checkpoint flown by the interceptors (InterceptorMode::kPolicy only).
  std::string adversary_policy = "policy/adversary_phase2.ckpt";
  int xai_samples = 2000;  ///< sampled Hero decisions per run, >= 0
  /// Steady-state window level as a fraction of the run's peak airborne count, in (0, 1].
  double steady_fraction = 0.9;
};

/// The controllers of a sweep that names none: the learned fleet policy (kFleet), MVP and no
/// avoidance (the domino-effect reference).
const std::vector<policy::AvoidanceMode>& defaultSweepModes();

/// The standard protocol (`utm sweep --protocol standard`): densities 50, 100, 200, 400, 700,
/// 1000 flights, 10 seeds, controllers none, mvp, mvp-moves, orca, fleet, hybrid; other fields
/// default.
SweepConfig standardProtocol(const std::string& corridor);

/// XAI scores of one (density, learned controller) row; NaN when there were too few decisions.
struct XaiScores {
  double transparency = NAN;  ///< decision transparency in [0, 1]
  double consistency = NAN;   ///< attribution consistency in [-1, 1] (needs >= 5 flights)
  int decisions = 0;          ///< decisions scored
  // Fleet policies (kFleet, kHybrid) only, over the decisions with at least one intruder
  // (xai/intruder_attribution.h): which intruder drove the decision.
  double attention_first = NAN;        ///< mean attention on the most threatening intruder, [0, 1]
  double top_attention_first = NAN;    ///< share whose most-attended intruder is it, [0, 1]
  double attribution_agreement = NAN;  ///< share whose gradient and attention agree, [0, 1]
};

/// One run (density, seed, controller): every metric by name, in sweepMetricNames() order
/// (counts, rates in [0, 1], times [s], ...; NaN where undefined).
struct SweepRun {
  int density = 0;
  int seed = 0;  ///< seed index in [0, seeds) (fleet seed = corridor file seed + seed)
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
  std::vector<std::pair<std::string, double>> metrics;
};

/// One (density, controller) row: every metric's mean over the seeds and its 95 % interval.
struct SweepRow {
  int density = 0;
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
  /// Every metric by name, in sweepMetricNames() order.
  std::vector<std::pair<std::string, MeanInterval>> metrics;
  XaiScores xai;  ///< kHero, kFleet and kHybrid rows only

  /// The named metric; throws std::out_of_range for an unknown name.
  const MeanInterval& metric(const std::string& name) const;
};

/// Names of the per-run metrics, in CSV column order.
const std::vector<std::string>& sweepMetricNames();

struct SweepResult {
  SweepConfig config;          ///< the configuration that was run (modes filled in)
  bool hero = false;           ///< a Hero policy was flown (config.policy)
  bool fleet = false;          ///< a fleet policy was flown (config.fleet_policy)
  bool adversary = false;      ///< interceptors flew config.adversary_policy
  std::vector<SweepRow> rows;  ///< by density (config order), then controller (config order)
  /// Every run, by density (config order), seed, then controller (config order).
  std::vector<SweepRun> runs;
  /// The domino effect parameter has a reference (a kNone controller was flown).
  bool dep_reference = false;
  /// Each controller's parameters (policy::controllerParameters on the first fleet; they come
  /// from the corridor file, so every density shares them), in config order.
  std::vector<std::pair<policy::AvoidanceMode, std::vector<policy::NamedParameter>>> parameters;
};

/// One finished run, for progress output. `done` counts finished runs in [1, total].
struct SweepJobReport {
  std::size_t done = 0, total = 0;
  int density = 0, seed = 0;
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
  const policy::FleetRunResult* result = nullptr;
};

/// One run (cell) of the sweep: a density (index into SweepConfig::densities), a seed index in
/// [0, seeds) and a controller.
struct SweepCellKey {
  int density_index = 0;
  int seed = 0;
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
};

/// What a finished run leaves for the aggregation (all a resumed sweep needs of it).
struct SweepCell {
  /// Every metric in sweepMetricNames() order; "dep" is NaN (set once all runs are known).
  std::vector<double> metrics;
  /// Sampled decisions of a learned controller (episode = job-unique flight id, step, obs).
  std::vector<xai::Decision> decisions;
};

/// Persistence of finished runs (tools/experiments/sweep_journal.h). Either may be empty.
struct SweepCellStore {
  /// A run finished earlier, which is then not flown again; nullopt when it must be flown.
  std::function<std::optional<SweepCell>(const SweepCellKey&)> find;
  /// Called after each run flown, possibly from several worker threads at once.
  std::function<void(const SweepCellKey&, const SweepCell&)> save;
};

/// Runs the sweep. `on_job` is called (serialised, from worker threads) after each run flown;
/// runs that `store.find` returns are not flown and not reported (`done` starts after them).
/// Largest sweep: densities x seeds x controllers runs (each run is one fleet simulation).
inline constexpr double kMaxSweepRuns = 1e6;

/// Throws std::invalid_argument for a density < 1, seeds or threads < 1, more than
/// kMaxSweepRuns runs, a steady fraction outside (0, 1], or a missing or wrong-role checkpoint;
/// scenario::ScenarioError for a bad corridor file.
SweepResult runSweep(const SweepConfig& config,
                     const std::function<void(const SweepJobReport&)>& on_job = {},
                     const SweepCellStore& store = {});

/// The table as CSV: header "density,controller,<m>,<m>_lo,<m>_hi for every metric m,
/// xai_decisions,decision_transparency,attribution_consistency,attention_first_intruder,
/// top_attention_first_intruder,attribution_agreement", one line per row; <m> is the mean over
/// seeds, _lo/_hi its 95 % interval (empty with one seed or an undefined metric); the XAI columns
/// are empty for rule-based controllers, the last three also for the Hero.
void writeSweepCsv(const SweepResult& result, std::ostream& out);

/// Every run as CSV: header "density,controller,seed,<metrics>", one line per run.
void writeSweepRunsCsv(const SweepResult& result, std::ostream& out);

/// The controllers' parameters as CSV: header "controller,parameter,value", one line each.
void writeSweepParametersCsv(const SweepResult& result, std::ostream& out);

/// Version of the sweep.json layout below ("format_version"); readers refuse a newer one.
inline constexpr int kSweepFormatVersion = 1;

/// The table as JSON: {"format_version" (kSweepFormatVersion), "corridor", "seeds",
/// "steady_fraction", "dep_reference" ("none" or null), "policy", "interceptors",
/// "adversary_policy", "parameters": {<controller>: {<name>: value}}, "rows": [{"density",
/// "controller", <metric>: mean, <metric>_ci: [lo, hi] or null, [xai fields]}], "runs":
/// [{"density", "seed", "controller", <metric>: value}]}; non-finite values are null.
nlohmann::json sweepJson(const SweepResult& result);

}  // namespace utm::experiments
