// Method (9): inference latency benchmarking.
//
// Definition: one "decision" is whatever the timed callable does (for a policy: logits of one
// observation and the greedy argmax). After `warmup` untimed calls (default 100), each of
// `trials` calls (default 1,000) is timed individually with std::chrono::steady_clock.
// Reported: mean, sample std, min, median, p99 and max in microseconds, and the maximum
// decision rate 1e6 / mean_us in Hz (real-time capable when >= 10 Hz).
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "xai/decision.h"
#include "xai/policy_model.h"

namespace utm::xai {

struct Latency {
  int warmup = 0;
  int trials = 0;
  double mean_us = 0.0;
  double std_us = 0.0;
  double min_us = 0.0;
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double decision_rate_hz = 0.0;  ///< 1e6 / mean_us
  bool real_time = false;         ///< decision_rate_hz >= 10
};

/// Times `fn(trial_index)`. warmup >= 0, trials >= 1 (std::invalid_argument otherwise).
Latency measureLatency(const std::function<void(int)>& fn, int warmup = 100, int trials = 1000);

/// Times greedy decisions of `model` cycling through the observations of `decisions`
/// (non-empty).
Latency policyLatency(const PolicyModel& model, std::span<const Decision> decisions,
                      int warmup = 100, int trials = 1000);

}  // namespace utm::xai
