#include "xai/latency.h"

#include <chrono>
#include <stdexcept>
#include <string>

#include "xai/stats.h"

namespace utm::xai {

Latency measureLatency(const std::function<void(int)>& fn, int warmup, int trials) {
  if (warmup < 0 || trials < 1) {
    throw std::invalid_argument("measureLatency: warmup " + std::to_string(warmup) + ", trials " +
                                std::to_string(trials));
  }
  for (int i = 0; i < warmup; ++i) fn(i);
  std::vector<double> us(trials);
  for (int i = 0; i < trials; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn(warmup + i);
    const auto t1 = std::chrono::steady_clock::now();
    us[i] = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  Latency r;
  r.warmup = warmup;
  r.trials = trials;
  const MeanStd ms = meanStd(us);
  r.mean_us = ms.mean;
  r.std_us = ms.std;
  r.min_us = percentile(us, 0.0);
  r.median_us = percentile(us, 0.5);
  r.p99_us = percentile(us, 0.99);
  r.max_us = percentile(us, 1.0);
  r.decision_rate_hz = r.mean_us > 0.0 ? 1e6 / r.mean_us : 0.0;
  r.real_time = r.decision_rate_hz >= 10.0;
  return r;
}

Latency policyLatency(const PolicyModel& model, std::span<const Decision> decisions, int warmup,
                      int trials) {
  if (decisions.empty()) throw std::invalid_argument("policyLatency: no observations");
  std::vector<float> z(model.numActions());
  volatile int sink = 0;
  auto fn = [&](int i) {
    const auto& obs = decisions[static_cast<std::size_t>(i) % decisions.size()].obs;
    model.logits(obs, z);
    int best = 0;
    for (int a = 1; a < static_cast<int>(z.size()); ++a) {
      if (z[a] > z[best]) best = a;
    }
    sink = best;
  };
  Latency r = measureLatency(fn, warmup, trials);
  (void)sink;
  return r;
}

}  // namespace utm::xai
