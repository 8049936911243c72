// Table II decision benchmark (`utm bench`): single-decision latency and batched throughput of
// the trained Scenario 1 and Scenario 2 Hero policies on Hero observations of real states.
//
// Single decision: batch-1 greedy decision (normalise + MLP + argmax, policy::Actor::greedy),
// timed one by one with std::chrono::steady_clock by xai::measureLatency after untimed warm-up
// decisions, cycling through the recorded observations. Batched throughput: 20 timed
// policy::Actor::greedyBatch calls on a batch of recorded observations after one untimed call.
// Optional anchor: the same decisions in PyTorch eager mode (tools/experiments/torch_anchor.h),
// timed in the same run, and their latency ratio to ours.
#pragma once

#include <string>
#include <vector>

#include "policy/actor.h"
#include "tools/experiments/torch_anchor.h"
#include "xai/latency.h"

namespace utm::experiments {

struct DecisionBenchConfig {
  int trials = 1000;                             ///< timed single decisions per policy, >= 2
  int warmup = 100;                              ///< untimed warm-up decisions per policy, >= 0
  int batch = 1024;                              ///< observations per batched forward pass, >= 1
  std::string scenario_dir = "scenarios/stock";  ///< folder of scenario1/2.pbtxt
  std::string policy_dir = "policy";             ///< folder of paper/hero_scenario1/2.ckpt
  bool torch = true;  ///< also time the PyTorch eager anchor (skipped when torch is missing)
  std::string torch_script = "tools/torch_anchor.py";  ///< the anchor's script
};

/// Timing of one policy.
struct DecisionTiming {
  xai::Latency single;               ///< batch-1 greedy decisions [us], rate [Hz]
  double batch_decisions_per_s = 0;  ///< decisions per second of the batched pass, > 0
};

/// One column of Table II: a setting, our timing and the paper's figures.
struct DecisionBenchRow {
  std::string key;           ///< "scenario1" or "scenario2" (JSON key)
  DecisionTiming timing;     ///< ours
  double paper_mean_us = 0;  ///< paper's mean latency [us]
  double paper_std_us = 0;   ///< paper's latency standard deviation [us]
  double paper_rate_hz = 0;  ///< paper's maximum decision rate [Hz]
  TorchAnchorResult torch;   ///< PyTorch eager on the same network (when config.torch)
  double torch_speedup = 0;  ///< torch mean latency / our mean latency; 0 when unavailable
};

struct DecisionBenchResult {
  std::string dense_kernel;            ///< policy::denseKernelName of the kernel in use
  std::vector<DecisionBenchRow> rows;  ///< Scenario 1, then Scenario 2
};

/// Hero observations (kHeroObsDim floats each) of one episode of `scenario_file` flown by the
/// route follower (adversaries by pursuit), one per step the Hero is flying. Throws
/// scenario::ScenarioError for a bad file.
std::vector<std::vector<float>> recordHeroObservations(const std::string& scenario_file);

/// Times `actor` on `observations` (non-empty, obsDim() floats each) as described above.
/// Throws std::invalid_argument for trials < 2, warmup < 0 or batch < 1.
DecisionTiming timeDecisions(policy::Actor& actor,
                             const std::vector<std::vector<float>>& observations,
                             const DecisionBenchConfig& config);

/// Runs Table II (and the PyTorch anchor when config.torch). Throws std::invalid_argument for a
/// config outside the ranges above, and std::runtime_error "<key>: <reason>" when a setting's
/// scenario or checkpoint fails to load.
DecisionBenchResult runDecisionBench(const DecisionBenchConfig& config);

}  // namespace utm::experiments
