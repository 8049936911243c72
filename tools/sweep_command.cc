// `utm sweep CORRIDOR --densities LIST [--seeds N] [--controller hero|mvp|none]... --out DIR
// [--json] [--threads N] [--policy FILE] [--interceptor policy|pursuit] [--adversary-policy
// FILE]`: runs every density x seed x controller of a corridor (interceptors fly the Adversary
// policy by default, policy::InterceptorMode),
// writes DIR/sweep.csv and DIR/sweep.json (every metric per density and controller, mean over
// seeds) with the XAI scores per density, and PNG plots through tools/plot_sweep.py.
// Results are identical at any thread count: every job's inputs depend only on (density, seed,
// controller) and results are stored by job index.
//
// XAI scores (Hero only, on a deterministic sample of decisions: every 10th step, up to
// --xai-samples per run, drones in slot order), computed by the xai/ library as `utm explain`
// does: decision transparency = 1 - mean entropy(pi(.|s)) / ln 6; attribution consistency = mean
// Spearman correlation over the pairs of 5 splits of whole flights of the per-feature mean
// |d logit_a* / d z| (z = the policy's normalised input).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/fleet_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tools/commands.h"
#include "tools/kind_hint.h"
#include "utm/actions.h"
#include "utm/feature_schema.h"
#include "xai/consistency.h"
#include "xai/decision.h"
#include "xai/entropy_metrics.h"
#include "xai/mlp_policy_model.h"
#include "xai/saliency.h"

namespace utm::tools {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string corridor;
  std::vector<int> densities;
  int seeds = 1;
  std::vector<std::string> controllers;
  std::string out;
  bool json = false;
  int threads = 1;
  std::string policy = "policy/hero_corridor.ckpt";
  std::string interceptor = "policy";  ///< policy::InterceptorMode name
  std::string adversary_policy = "policy/adversary_phase2.ckpt";
  int xai_samples = 2000;
  bool plots = true;
};

struct Job {
  int density = 0;
  int seed = 0;
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
  policy::FleetRunResult result;
  std::vector<xai::Decision> decisions;  ///< sampled Hero decisions (episode = flight slot)
};

// Samples the Hero decisions of the current step (every 10th step, drones in slot order, up to
// max_samples per run). The episode id is the flight slot plus `episode_base`, so consistency
// splits group whole flights.
void sampleDecisions(const policy::FleetController& c, int step, int max_samples, int episode_base,
                     std::vector<xai::Decision>& out) {
  if (step % 10 != 0) return;
  const auto obs = c.lastObservations();
  const auto slots = c.lastCooperative();
  for (Eigen::Index k = 0; k < obs.cols() && static_cast<int>(out.size()) < max_samples; ++k) {
    xai::Decision d;
    d.episode = episode_base + slots[k];
    d.step = step;
    d.obs.assign(obs.col(k).data(), obs.col(k).data() + kHeroObsDim);
    out.push_back(std::move(d));
  }
}

struct XaiScores {
  double transparency = NAN, consistency = NAN;
  int decisions = 0;
};

// Decision transparency (xai/entropy_metrics.h) and attribution consistency (xai/consistency.h,
// 5 splits of whole flights) with the `utm explain` defaults: saliency of the chosen action's
// logit, in the network's input space. The greedy fleet controller took argmax pi.
XaiScores score(const xai::MlpPolicyModel& model, std::vector<xai::Decision> decisions) {
  XaiScores s;
  s.decisions = static_cast<int>(decisions.size());
  if (decisions.empty()) return s;
  for (auto& d : decisions) d.action = xai::greedyAction(model, d.obs);
  xai::fillProbabilities(model, decisions);
  s.transparency = xai::decisionTransparency(decisions, model.numActions());
  constexpr int kSplits = 5;
  std::set<int> flights;
  for (const auto& d : decisions) flights.insert(d.episode);
  if (static_cast<int>(flights.size()) < kSplits) return s;
  xai::AttributionMatrix sal =
      xai::saliencyMatrix(model, decisions, xai::AttributionTarget::kChosenLogit);
  xai::scaleColumns(sal, model.inputScale());
  s.consistency = xai::attributionConsistency(sal, decisions, kSplits).mean;
  return s;
}

// Every metric of a run, by name, in CSV column order.
std::vector<std::pair<std::string, double>> metricList(const policy::FleetRunResult& r) {
  const RunMetrics& m = r.metrics;
  return {
      {"drones", double(r.drones)},
      {"peak_airborne", double(r.peak_airborne)},
      {"steps", double(r.steps)},
      {"collisions", double(m.collisions)},
      {"nmac_events", double(m.nmac_events)},
      {"loss_events", double(m.loss_events)},
      {"conflicts", double(m.conflicts)},
      {"los_pair_time_s", m.los_pair_time_s},
      {"los_flight_time_s", m.los_flight_time_s},
      {"max_severity", m.max_severity},
      {"mean_severity", m.mean_severity},
      {"intrusion_prevention_rate", m.intrusion_prevention_rate},
      {"geofence_violations", double(m.geofence_violations)},
      {"flights_ended", double(m.flights_ended)},
      {"goals_reached", double(m.goals_reached)},
      {"goal_rate", m.goal_rate},
      {"mean_path_efficiency", m.mean_path_efficiency},
      {"mean_delay_s", m.mean_delay_s},
      {"collisions_per_flight", m.flights_ended > 0 ? double(m.collisions) / m.flights_ended : 0.0},
      {"los_per_flight", m.flights_ended > 0 ? double(m.loss_events) / m.flights_ended : 0.0}};
}

int runSweep(const SweepOptions& o) {
  const scenario::CorridorScenario corridor = scenario::loadCorridor(o.corridor);
  std::vector<policy::AvoidanceMode> modes;
  for (const std::string& c : o.controllers) modes.push_back(policy::parseAvoidanceMode(c));
  if (modes.empty()) {
    modes = {policy::AvoidanceMode::kHero, policy::AvoidanceMode::kMvp,
             policy::AvoidanceMode::kNone};
  }
  std::unique_ptr<policy::Actor> hero;
  std::unique_ptr<xai::MlpPolicyModel> hero_model;
  if (std::find(modes.begin(), modes.end(), policy::AvoidanceMode::kHero) != modes.end()) {
    if (!fs::exists(o.policy)) {
      std::cerr << "utm sweep: Hero policy not found: " << o.policy
                << " (pass --policy FILE or drop --controller hero)\n";
      return kExitBadInput;
    }
    const policy::Checkpoint ck = policy::loadCheckpoint(o.policy);
    hero = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
    hero_model = std::make_unique<xai::MlpPolicyModel>(ck);
  }
  const policy::InterceptorMode interceptors = policy::parseInterceptorMode(o.interceptor);
  std::unique_ptr<policy::Actor> adversary;
  if (interceptors == policy::InterceptorMode::kPolicy) {
    if (!fs::exists(o.adversary_policy)) {
      std::cerr << "utm sweep: Adversary policy not found: " << o.adversary_policy
                << " (pass --adversary-policy FILE or --interceptor pursuit)\n";
      return kExitBadInput;
    }
    policy::Checkpoint ck = policy::loadCheckpoint(o.adversary_policy);
    if (ck.role != policy::PolicyRole::kAdversary) {
      std::cerr << "utm sweep: --adversary-policy " << o.adversary_policy
                << " is not an Adversary checkpoint\n";
      return kExitBadInput;
    }
    adversary = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
  }
  // Fleets per (density, seed), built once and shared read-only by the controllers' jobs.
  const int nd = static_cast<int>(o.densities.size());
  std::vector<Fleet> fleets(nd * o.seeds);
  std::vector<Job> jobs;
  for (int d = 0; d < nd; ++d) {
    for (int s = 0; s < o.seeds; ++s) {
      scenario::CorridorOptions co;
      co.flights = o.densities[d];
      fleets[d * o.seeds + s] =
          scenario::buildCorridorFleet(corridor, corridor.seed() + s, co, o.corridor);
      for (const auto m : modes) jobs.push_back({o.densities[d], s, m, {}, {}});
    }
  }
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex io;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < jobs.size();) {
      Job& j = jobs[k];
      const int d = static_cast<int>(std::find(o.densities.begin(), o.densities.end(), j.density) -
                                     o.densities.begin());
      const Fleet& f = fleets[d * o.seeds + j.seed];
      policy::FleetStepHook hook;
      if (j.mode == policy::AvoidanceMode::kHero) {
        // Episode ids unique over the jobs pooled per (density, controller).
        const int base = static_cast<int>(k) * f.size();
        hook = [&, base](const FleetSim& sim, const policy::FleetController& c) {
          sampleDecisions(c, sim.state().step, o.xai_samples, base, j.decisions);
        };
      }
      j.result = policy::runFleet(f, j.mode, hero.get(), deriveSeed(corridor.seed(), j.seed), hook,
                                  DetectionMode::kGrid, interceptors, adversary.get());
      const std::size_t n = ++done;
      std::lock_guard<std::mutex> lock(io);
      std::cerr << fmt::format(
          "[{}/{}] density {} seed {} {}: {} drones, {} steps, {} LoS, {} "
          "collisions, goal rate {:.3f}\n",
          n, jobs.size(), j.density, j.seed, policy::avoidanceModeName(j.mode), j.result.drones,
          j.result.steps, j.result.metrics.loss_events, j.result.metrics.collisions,
          j.result.metrics.goal_rate);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  // Aggregate: mean over seeds per (density, controller); XAI pooled over seeds.
  fs::create_directories(o.out);
  nlohmann::json out;
  out["corridor"] = o.corridor;
  out["seeds"] = o.seeds;
  out["policy"] = hero ? o.policy : "";
  out["interceptors"] = policy::interceptorModeName(interceptors);
  out["adversary_policy"] = adversary ? o.adversary_policy : "";
  std::ofstream csv(fs::path(o.out) / "sweep.csv");
  bool header = false;
  for (int d = 0; d < nd; ++d) {
    for (const auto m : modes) {
      std::vector<std::pair<std::string, double>> sum;
      std::vector<xai::Decision> pooled;
      for (const Job& j : jobs) {
        if (j.density != o.densities[d] || j.mode != m) continue;
        const auto list = metricList(j.result);
        if (sum.empty()) {
          sum = list;
          for (auto& [k, v] : sum) v = 0;
        }
        for (std::size_t i = 0; i < list.size(); ++i) sum[i].second += list[i].second / o.seeds;
        pooled.insert(pooled.end(), j.decisions.begin(), j.decisions.end());
      }
      const XaiScores x =
          m == policy::AvoidanceMode::kHero ? score(*hero_model, std::move(pooled)) : XaiScores{};
      nlohmann::json row;
      row["density"] = o.densities[d];
      row["controller"] = policy::avoidanceModeName(m);
      for (const auto& [k, v] : sum) row[k] = std::isfinite(v) ? nlohmann::json(v) : nullptr;
      if (m == policy::AvoidanceMode::kHero) {
        row["xai_decisions"] = x.decisions;
        row["decision_transparency"] =
            std::isfinite(x.transparency) ? nlohmann::json(x.transparency) : nullptr;
        row["attribution_consistency"] =
            std::isfinite(x.consistency) ? nlohmann::json(x.consistency) : nullptr;
      }
      out["rows"].push_back(row);
      if (!header) {
        csv << "density,controller";
        for (const auto& [k, v] : sum) csv << "," << k;
        csv << ",xai_decisions,decision_transparency,attribution_consistency\n";
        header = true;
      }
      csv << o.densities[d] << "," << policy::avoidanceModeName(m);
      for (const auto& [k, v] : sum) csv << "," << fmt::format("{:.10g}", v);
      if (m == policy::AvoidanceMode::kHero) {
        csv << "," << x.decisions << "," << fmt::format("{:.6g}", x.transparency) << ","
            << fmt::format("{:.6g}", x.consistency) << "\n";
      } else {
        csv << ",,,\n";
      }
    }
  }
  csv.close();
  std::ofstream(fs::path(o.out) / "sweep.json") << out.dump(2) << "\n";
  if (o.plots) {
    const std::string script = std::string(UTM_SOURCE_DIR) + "/tools/plot_sweep.py";
    // Debian's interpreter has python3-matplotlib; UTM_PYTHON overrides.
    const char* env = std::getenv("UTM_PYTHON");
    const std::string py = env != nullptr                   ? env
                           : fs::exists("/usr/bin/python3") ? "/usr/bin/python3"
                                                            : "python3";
    const std::string cmd = fmt::format("'{}' '{}' '{}' '{}' >&2", py, script,
                                        (fs::path(o.out) / "sweep.csv").string(), o.out);
    if (std::system(cmd.c_str()) != 0) std::cerr << "utm sweep: plotting failed (" << cmd << ")\n";
  }
  if (o.json)
    std::cout << out.dump(2) << "\n";
  else
    std::cout << "wrote " << (fs::path(o.out) / "sweep.csv").string() << " and sweep.json\n";
  return kExitOk;
}

}  // namespace

void addSweepCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Density sweep of a corridor per controller");
  cmd->add_option("corridor", o->corridor, "corridor file (.pbtxt)")->required();
  cmd->add_option("--densities", o->densities, "flights per run (comma list)")
      ->delimiter(',')
      ->required();
  cmd->add_option("--seeds", o->seeds, "seeds per density")->check(CLI::PositiveNumber);
  cmd->add_option("--controller", o->controllers, "hero, mvp, none (repeatable; default all)");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--json", o->json, "print the JSON table");
  cmd->add_option("--threads", o->threads, "parallel runs")->check(CLI::PositiveNumber);
  cmd->add_option("--policy", o->policy,
                  "Hero checkpoint (default: the corridor-trained Hero; "
                  "policy/hero_scenario2.ckpt for the template Hero)")
      ->capture_default_str();
  cmd->add_option("--interceptor", o->interceptor,
                  "interceptors fly the Adversary policy or scripted pursuit")
      ->check(CLI::IsMember({"policy", "pursuit"}))
      ->capture_default_str();
  cmd->add_option("--adversary-policy", o->adversary_policy,
                  "Adversary checkpoint (--interceptor policy)")
      ->capture_default_str();
  cmd->add_option("--xai-samples", o->xai_samples, "sampled Hero decisions per run");
  cmd->add_flag("!--no-plots", o->plots, "skip the PNG plots");
  cmd->callback([o, &exit_code] {
    try {
      for (int d : o->densities) {
        if (d < 1) throw std::invalid_argument("--densities: " + std::to_string(d) + " < 1");
      }
      exit_code = runSweep(*o);
    } catch (const scenario::ScenarioError& e) {
      std::cerr << loadErrorMessage(e) << "\n";
      exit_code = kExitBadInput;
    } catch (const std::invalid_argument& e) {
      std::cerr << "utm sweep: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "utm sweep: " << e.what() << "\n";
      exit_code = kExitFailure;
    }
  });
}

}  // namespace utm::tools
