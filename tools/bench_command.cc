// `utm bench [--json]`: Table II decision latency and batched throughput
// (tools/experiments/decision_bench.h) with the PyTorch eager anchor when torch is importable
// (`--no-torch` skips it); `--fleet` runs the fleet step benchmark instead.
#include <fmt/format.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "tools/commands.h"
#include "tools/data_paths.h"
#include "tools/experiments/decision_bench.h"
#include "tools/experiments/json_text.h"

namespace utm::tools {

namespace {

struct BenchOptions {
  experiments::DecisionBenchConfig config;
  bool json = false;
  bool fleet = false;
};

void printJson(const experiments::DecisionBenchConfig& c,
               const experiments::DecisionBenchResult& res) {
  nlohmann::ordered_json out;
  out["trials"] = c.trials;
  out["warmup"] = c.warmup;
  out["batch"] = c.batch;
  out["dense_kernel"] = res.dense_kernel;
  for (const experiments::DecisionBenchRow& r : res.rows) {
    out[r.key] = {{"mean_us", r.timing.single.mean_us},
                  {"std_us", r.timing.single.std_us},
                  {"min_us", r.timing.single.min_us},
                  {"median_us", r.timing.single.median_us},
                  {"decision_rate_hz", r.timing.single.decision_rate_hz},
                  {"batch_decisions_per_s", r.timing.batch_decisions_per_s},
                  {"paper_mean_us", r.paper_mean_us},
                  {"paper_std_us", r.paper_std_us},
                  {"paper_decision_rate_hz", r.paper_rate_hz}};
    if (c.torch) {
      nlohmann::ordered_json t = {{"available", r.torch.available}, {"note", r.torch.note}};
      if (r.torch.available) {
        t["mean_us"] = r.torch.single.mean_us;
        t["std_us"] = r.torch.single.std_us;
        t["min_us"] = r.torch.single.min_us;
        t["median_us"] = r.torch.single.median_us;
        t["speedup"] = r.torch_speedup;
        t["greedy_agreeing"] = r.torch.agreeing;
        t["compared"] = r.torch.compared;
        t["max_logit_diff"] = r.torch.max_logit_diff;
      }
      out[r.key]["torch"] = t;
    }
  }
  std::cout << experiments::jsonText(out) << "\n";
}

void printTable(const experiments::DecisionBenchConfig& c,
                const experiments::DecisionBenchResult& res) {
  const xai::Latency& s1 = res.rows[0].timing.single;
  const xai::Latency& s2 = res.rows[1].timing.single;
  std::cout << fmt::format(
      "Table II: single-decision latency ({} timed decisions after {} warm-up, batch-1 greedy "
      "normalise + MLP + argmax)\n",
      c.trials, c.warmup);
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "", "Scenario 1", "Scenario 2");
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "mean latency (ours)",
                           fmt::format("{:.2f} ± {:.2f} µs", s1.mean_us, s1.std_us),
                           fmt::format("{:.2f} ± {:.2f} µs", s2.mean_us, s2.std_us));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "mean latency (paper)", "64 ± 46 µs",
                           "56 ± 14 µs");
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "max decision rate (ours)",
                           fmt::format("{:.0f} Hz", s1.decision_rate_hz),
                           fmt::format("{:.0f} Hz", s2.decision_rate_hz));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "max decision rate (paper)", "15,732 Hz",
                           "17,951 Hz");
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n",
                           fmt::format("batch {} throughput ({})", c.batch, res.dense_kernel),
                           fmt::format("{:.3g} dec/s", res.rows[0].timing.batch_decisions_per_s),
                           fmt::format("{:.3g} dec/s", res.rows[1].timing.batch_decisions_per_s));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "real-time capable (>= 10 Hz)",
                           s1.decision_rate_hz >= 10 ? "yes" : "no",
                           s2.decision_rate_hz >= 10 ? "yes" : "no");
  if (!c.torch) return;
  const experiments::TorchAnchorResult& t1 = res.rows[0].torch;
  const experiments::TorchAnchorResult& t2 = res.rows[1].torch;
  if (!t1.available || !t2.available) {
    std::cout << "PyTorch eager anchor skipped: " << (t1.available ? t2.note : t1.note) << "\n";
    return;
  }
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "PyTorch eager, same net",
                           fmt::format("{:.2f} ± {:.2f} µs", t1.single.mean_us, t1.single.std_us),
                           fmt::format("{:.2f} ± {:.2f} µs", t2.single.mean_us, t2.single.std_us));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "speed-up vs PyTorch eager",
                           fmt::format("{:.1f}x", res.rows[0].torch_speedup),
                           fmt::format("{:.1f}x", res.rows[1].torch_speedup));
  std::cout << fmt::format("{:<28} {:>22} {:>22}\n", "greedy agrees with PyTorch",
                           fmt::format("{}/{}", t1.agreeing, t1.compared),
                           fmt::format("{}/{}", t2.agreeing, t2.compared));
  std::cout << fmt::format("({}; max |logit difference| {:.2g} / {:.2g})\n", t1.note,
                           t1.max_logit_diff, t2.max_logit_diff);
}

int runBench(const BenchOptions& o) {
  experiments::DecisionBenchResult res;
  try {
    res = experiments::runDecisionBench(o.config);
  } catch (const std::invalid_argument&) {
    std::cerr << "utm bench: need --trials >= 2, --warmup >= 0, --batch >= 1\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm bench: " << e.what() << "\n";
    return kExitFailure;
  }
  if (o.json) {
    printJson(o.config, res);
  } else {
    printTable(o.config, res);
  }
  return kExitOk;
}

}  // namespace

void addBenchCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<BenchOptions>();
  experiments::DecisionBenchConfig& c = o->config;
  // Shipped data by default (tools/data_paths.h); paths given as options keep their meaning.
  c.scenario_dir = shippedPath(c.scenario_dir);
  c.policy_dir = shippedPath(c.policy_dir);
  auto* cmd =
      app.add_subcommand("bench", "Table II: policy decision latency and batched throughput");
  cmd->add_flag("--json", o->json, "Print JSON (scenario1.mean_us, scenario1.std_us, ...)");
  cmd->add_flag("--fleet", o->fleet,
                "Fleet step benchmark instead: 100/1,000/10,000 drones, spatial index vs "
                "brute force (JSON: fleet.<N>.step_ms, fleet.<N>.bruteforce_step_ms)");
  cmd->add_flag_function(
      "--no-torch", [&c](std::int64_t) { c.torch = false; },
      "Skip the PyTorch eager anchor (tools/torch_anchor.py, $UTM_PYTHON or "
      "/usr/bin/python3 with torch; skipped anyway when torch is missing)");
  cmd->add_option("--torch-script", c.torch_script, "The PyTorch anchor's script")
      ->capture_default_str();
  cmd->add_option("--trials", c.trials, "Timed decisions per policy")->capture_default_str();
  cmd->add_option("--warmup", c.warmup, "Untimed warm-up decisions")->capture_default_str();
  cmd->add_option("--batch", c.batch, "Batch size of the throughput test")->capture_default_str();
  cmd->add_option("--scenario-dir", c.scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", c.policy_dir, "Folder of the trained checkpoints")
      ->capture_default_str();
  cmd->callback(
      [o, &exit_code] { exit_code = o->fleet ? runFleetBenchDefault(o->json) : runBench(*o); });
}

}  // namespace utm::tools
