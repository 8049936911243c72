// Density sweep of a corridor (docs/corridors.md): every density x seed x controller of one
// corridor file is flown, and the metrics are averaged over seeds per (density, controller),
// with XAI scores of the Hero policy per density.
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
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "policy/controller_parameters.h"
#include "policy/fleet_controller.h"

namespace utm::experiments {

struct SweepConfig {
  std::string corridor;        ///< corridor file path (NAME.corridor.pbtxt)
  std::vector<int> densities;  ///< flights per run, each >= 1, at least one
  int seeds = 1;               ///< seeds per density, >= 1 (fleet seed = file seed + s)
  /// Controllers of the cooperative drones; empty means hero, mvp and none.
  std::vector<policy::AvoidanceMode> modes;
  int threads = 1;  ///< parallel runs, >= 1 (results do not depend on it)
  std::string policy = "policy/hero_corridor.ckpt";  ///< Hero checkpoint path (kHero)
  policy::InterceptorMode interceptors = policy::InterceptorMode::kPolicy;
  /// Adversary checkpoint flown by the interceptors (InterceptorMode::kPolicy only).
  std::string adversary_policy = "policy/adversary_phase2.ckpt";
  int xai_samples = 2000;  ///< sampled Hero decisions per run, >= 0
};

/// XAI scores of one (density, Hero) row; NaN when there were too few decisions.
struct XaiScores {
  double transparency = NAN;  ///< decision transparency in [0, 1]
  double consistency = NAN;   ///< attribution consistency in [-1, 1] (needs >= 5 flights)
  int decisions = 0;          ///< decisions scored
};

/// One (density, controller) row: metrics are means over the seeds.
struct SweepRow {
  int density = 0;
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
  /// Every metric by name, in CSV column order (counts, rates in [0, 1], times [s], ...).
  std::vector<std::pair<std::string, double>> metrics;
  XaiScores xai;  ///< kHero rows only
};

struct SweepResult {
  SweepConfig config;          ///< the configuration that was run (modes filled in)
  bool hero = false;           ///< a Hero policy was flown (config.policy)
  bool adversary = false;      ///< interceptors flew config.adversary_policy
  std::vector<SweepRow> rows;  ///< by density (config order), then controller (config order)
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

/// Runs the sweep. `on_job` is called (serialised, from worker threads) after each run.
/// Throws std::invalid_argument for a density < 1, seeds or threads < 1, or a missing or
/// wrong-role checkpoint; scenario::ScenarioError for a bad corridor file.
SweepResult runSweep(const SweepConfig& config,
                     const std::function<void(const SweepJobReport&)>& on_job = {});

/// The table as CSV: header "density,controller,<metrics>,xai_decisions,
/// decision_transparency,attribution_consistency", one line per row.
void writeSweepCsv(const SweepResult& result, std::ostream& out);

/// The controllers' parameters as CSV: header "controller,parameter,value", one line each.
void writeSweepParametersCsv(const SweepResult& result, std::ostream& out);

/// The table as JSON: {"corridor", "seeds", "policy", "interceptors", "adversary_policy",
/// "parameters": {<controller>: {<name>: value}}, "rows": [{"density", "controller",
/// <metrics>, [xai fields]}]}; non-finite values are null.
nlohmann::json sweepJson(const SweepResult& result);

}  // namespace utm::experiments
