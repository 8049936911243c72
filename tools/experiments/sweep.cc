#include "tools/experiments/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "policy/checkpoint.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tools/experiments/role_checkpoint.h"
#include "tools/experiments/sweep_window.h"
#include "utm/feature_schema.h"
#include "xai/consistency.h"
#include "xai/decision.h"
#include "xai/entropy_metrics.h"
#include "xai/intruder_attribution.h"
#include "xai/mlp_policy_model.h"
#include "xai/saliency.h"
#include "xai/set_policy_model.h"

namespace utm::experiments {
namespace {

constexpr double kNaN = NAN;

struct Job {
  int density_index = 0;
  int seed = 0;
  policy::AvoidanceMode mode = policy::AvoidanceMode::kNone;
  policy::FleetRunResult result;
  std::vector<std::pair<std::string, double>> metrics;  ///< metricList of the run
  std::vector<xai::Decision> decisions;  ///< sampled Hero decisions (episode = flight slot)
};

// Samples the Hero decisions of the current step (every 10th step, drones in slot order, up to
// max_samples per run). The episode id is the flight slot plus `episode_base`, so consistency
// splits group whole flights.
// Fleet-policy controllers (kFleet, kHybrid) sample their multi-intruder observations.
void sampleDecisions(const policy::FleetController& c, int step, int max_samples, int episode_base,
                     std::vector<xai::Decision>& out) {
  if (step % 10 != 0) return;
  const bool fleet = policy::fleetPolicyMode(c.mode());
  const auto obs = fleet ? c.lastFleetObservations() : c.lastObservations();
  const auto slots = c.lastCooperative();
  for (Eigen::Index k = 0; k < obs.cols() && static_cast<int>(out.size()) < max_samples; ++k) {
    xai::Decision d;
    d.episode = episode_base + slots[k];
    d.step = step;
    d.obs.assign(obs.col(k).data(), obs.col(k).data() + obs.rows());
    out.push_back(std::move(d));
  }
}

// True for the rows that carry XAI scores (a learned policy decides).
bool explained(policy::AvoidanceMode m) {
  return m == policy::AvoidanceMode::kHero || policy::fleetPolicyMode(m);
}

// Decision transparency (xai/entropy_metrics.h) and attribution consistency (xai/consistency.h,
// 5 splits of whole flights) with the `utm explain` defaults: saliency of the chosen action's
// logit, in the network's input space. The greedy fleet controller took argmax pi.
// Fleet policies also get the per-intruder attribution (xai/intruder_attribution.h).
XaiScores score(const xai::PolicyModel& model, std::vector<xai::Decision> decisions) {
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
  if (const auto* set = dynamic_cast<const xai::SetPolicyModel*>(&model)) {
    const xai::IntruderAttributionSummary a =
        xai::summariseIntruderAttributions(xai::intruderAttributions(*set, decisions));
    s.attention_first = a.mean_attention_slot0;
    s.top_attention_first = a.top_attention_is_slot0;
    s.attribution_agreement = a.gradient_agrees_with_attention;
  }
  return s;
}

// a / b, NaN when b is not > 0.
double ratio(double a, double b) { return b > 0.0 ? a / b : kNaN; }

// Every metric of a run, by name, in CSV column order (sweepMetricNames); "dep" is NaN here and
// filled in once the "none" run of the same density and seed is known.
std::vector<std::pair<std::string, double>> metricList(const policy::FleetRunResult& r,
                                                       const SteadyStateRecorder& rec,
                                                       double steady_fraction) {
  const RunMetrics& m = r.metrics;
  const double flights = double(m.flights_ended);
  const double fh = rec.flightHours();
  const SteadyWindowMetrics w = rec.window(steady_fraction);
  const FlightGroupTotals& coop = r.cooperative;
  const double coop_ended = double(coop.flights_ended);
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
      {"los_per_flight", m.flights_ended > 0 ? double(m.loss_events) / m.flights_ended : 0.0},
      {"flight_hours", fh},
      {"nmac_per_flight", ratio(double(m.nmac_events), flights)},
      {"conflicts_per_flight", ratio(double(m.conflicts), flights)},
      {"los_time_per_flight_s", ratio(m.los_pair_time_s, flights)},
      {"collisions_per_flight_hour", ratio(double(m.collisions), fh)},
      {"los_per_flight_hour", ratio(double(m.loss_events), fh)},
      {"nmac_per_flight_hour", ratio(double(m.nmac_events), fh)},
      {"conflicts_per_flight_hour", ratio(double(m.conflicts), fh)},
      {"los_time_per_flight_hour_s", ratio(m.los_pair_time_s, fh)},
      {"multi_conflict_share",
       m.conflict_flights > 0 ? double(m.multi_conflict_flights) / m.conflict_flights : 0.0},
      {"extra_path_pct", 100.0 * (m.mean_path_efficiency - 1.0)},
      {"delay_pct", 100.0 * ratio(m.mean_delay_s, m.mean_nominal_time_s)},
      {"dep", kNaN},
      {"steady_first_step", double(w.first_step)},
      {"steady_last_step", double(w.last_step)},
      {"steady_time_s", w.time_s},
      {"steady_flight_hours", w.flight_hours},
      {"steady_collisions", double(w.collisions)},
      {"steady_nmac_events", double(w.nmac_events)},
      {"steady_loss_events", double(w.loss_events)},
      {"steady_conflicts", double(w.conflicts)},
      {"steady_los_pair_time_s", w.los_pair_time_s},
      {"steady_intrusion_prevention_rate",
       w.conflicts > 0 ? 1.0 - double(w.loss_events) / double(w.conflicts) : 1.0},
      {"steady_collisions_per_flight_hour", ratio(double(w.collisions), w.flight_hours)},
      {"steady_los_per_flight_hour", ratio(double(w.loss_events), w.flight_hours)},
      {"steady_nmac_per_flight_hour", ratio(double(w.nmac_events), w.flight_hours)},
      {"steady_conflicts_per_flight_hour", ratio(double(w.conflicts), w.flight_hours)},
      {"steady_los_time_per_flight_hour_s", ratio(w.los_pair_time_s, w.flight_hours)},
      {"steady_flights_ended", double(w.flights_ended)},
      {"steady_goal_rate", ratio(double(w.goals_reached), double(w.flights_ended))},
      {"steady_extra_path_pct", 100.0 * (w.mean_path_efficiency - 1.0)},
      {"steady_delay_pct", 100.0 * ratio(w.mean_delay_s, w.mean_nominal_time_s)},
      {"coop_flights_ended", double(coop.flights_ended)},
      {"coop_collisions_per_flight", ratio(double(coop.collisions), coop_ended)},
      {"coop_nmac_per_flight", ratio(double(coop.nmac_events), coop_ended)},
      {"coop_los_per_flight", ratio(double(coop.loss_events), coop_ended)},
      {"coop_los_time_per_flight_s", ratio(coop.los_time_s, coop_ended)},
      {"coop_goal_rate", ratio(double(coop.goals_reached), coop_ended)},
      {"guard_override_share", ratio(double(r.guard_overrides), double(r.guarded_decisions))}};
}

// Index of the named metric in metricList's order.
std::size_t metricIndex(const std::string& name) {
  const auto& names = sweepMetricNames();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

// An interval bound for the CSV: empty when undefined.
std::string csvValue(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

}  // namespace

const std::vector<policy::AvoidanceMode>& defaultSweepModes() {
  static const std::vector<policy::AvoidanceMode> modes = {
      policy::AvoidanceMode::kFleet, policy::AvoidanceMode::kMvp, policy::AvoidanceMode::kNone};
  return modes;
}

SweepConfig standardProtocol(const std::string& corridor) {
  SweepConfig c;
  c.corridor = corridor;
  c.densities = {50, 100, 200, 400, 700, 1000};
  c.seeds = 10;
  c.modes = {policy::AvoidanceMode::kNone,     policy::AvoidanceMode::kMvp,
             policy::AvoidanceMode::kMvpMoves, policy::AvoidanceMode::kOrca,
             policy::AvoidanceMode::kFleet,    policy::AvoidanceMode::kHybrid};
  return c;
}

const std::vector<std::string>& sweepMetricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [k, v] : metricList({}, {}, 1.0)) n.push_back(k);
    return n;
  }();
  return names;
}

const MeanInterval& SweepRow::metric(const std::string& name) const {
  for (const auto& [k, v] : metrics) {
    if (k == name) return v;
  }
  throw std::out_of_range("no sweep metric " + name);
}

SweepResult runSweep(const SweepConfig& config,
                     const std::function<void(const SweepJobReport&)>& on_job,
                     const SweepCellStore& store) {
  SweepResult res;
  res.config = config;
  SweepConfig& o = res.config;
  if (o.densities.empty()) throw std::invalid_argument("no densities");
  for (const int d : o.densities) {
    if (d < 1) throw std::invalid_argument("density " + std::to_string(d) + " < 1");
  }
  if (o.seeds < 1) throw std::invalid_argument("seeds < 1");
  if (o.threads < 1) throw std::invalid_argument("threads < 1");
  if (!(o.steady_fraction > 0.0 && o.steady_fraction <= 1.0)) {
    throw std::invalid_argument(fmt::format("steady fraction {} not in (0, 1]", o.steady_fraction));
  }
  if (o.modes.empty()) o.modes = defaultSweepModes();
  const double runs =
      static_cast<double>(o.densities.size()) * o.seeds * static_cast<double>(o.modes.size());
  if (runs > kMaxSweepRuns) {
    throw std::invalid_argument(fmt::format(
        "{} densities x {} seeds x {} controllers = {:.3g} runs, more than {:.0g}: sweep fewer",
        o.densities.size(), o.seeds, o.modes.size(), runs, kMaxSweepRuns));
  }
  const scenario::CorridorScenario corridor = scenario::loadCorridor(o.corridor);
  for (const int d : o.densities) {
    try {
      scenario::CorridorOptions co;
      co.flights = d;
      scenario::checkFleetBudget(corridor, co, o.corridor);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("density {}", e.what()));
    }
  }
  std::unique_ptr<policy::Actor> hero;
  std::unique_ptr<xai::MlpPolicyModel> hero_model;
  if (std::find(o.modes.begin(), o.modes.end(), policy::AvoidanceMode::kHero) != o.modes.end()) {
    const policy::Checkpoint ck =
        loadRoleCheckpoint(o.policy, policy::PolicyRole::kHero, "Hero",
                           "pass --policy FILE or drop --controller hero");
    hero = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
    hero_model = std::make_unique<xai::MlpPolicyModel>(ck);
  }
  std::unique_ptr<policy::FleetActor> fleet_policy;
  std::unique_ptr<xai::SetPolicyModel> fleet_model;
  if (std::any_of(o.modes.begin(), o.modes.end(), policy::fleetPolicyMode)) {
    const policy::Checkpoint ck = loadFleetCheckpoint(
        o.fleet_policy, "pass --fleet-policy FILE or drop --controller fleet/hybrid");
    fleet_policy = std::make_unique<policy::FleetActor>(*ck.set_policy, ck.normalizer);
    fleet_model = std::make_unique<xai::SetPolicyModel>(ck);
  }
  std::unique_ptr<policy::Actor> adversary;
  if (o.interceptors == policy::InterceptorMode::kPolicy) {
    const policy::Checkpoint ck =
        loadRoleCheckpoint(o.adversary_policy, policy::PolicyRole::kAdversary, "Adversary",
                           "pass --adversary-policy FILE or --interceptor pursuit");
    adversary = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
  }
  res.hero = hero != nullptr;
  res.fleet = fleet_policy != nullptr;
  res.adversary = adversary != nullptr;

  // Fleets per (density, seed), built once and shared read-only by the controllers' jobs.
  const int nd = static_cast<int>(o.densities.size());
  std::vector<Fleet> fleets(static_cast<std::size_t>(nd) * o.seeds);
  std::vector<Job> jobs;
  for (int d = 0; d < nd; ++d) {
    for (int s = 0; s < o.seeds; ++s) {
      scenario::CorridorOptions co;
      co.flights = o.densities[d];
      fleets[d * o.seeds + s] =
          scenario::buildCorridorFleet(corridor, corridor.seed() + s, co, o.corridor);
      for (const auto m : o.modes) jobs.push_back({d, s, m, {}, {}, {}});
    }
  }
  IntruderObservationParams fleet_obs;
  if (fleet_policy) fleet_obs.max_intruders = fleet_policy->maxIntruders();
  for (const auto m : o.modes) {
    res.parameters.emplace_back(m, policy::controllerParameters(fleets[0], m, {}, {}, fleet_obs));
  }
  // Runs finished earlier (a resumed sweep) are taken as they were stored.
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    Job& j = jobs[k];
    std::optional<SweepCell> cell;
    if (store.find) cell = store.find({j.density_index, j.seed, j.mode});
    if (!cell) {
      pending.push_back(k);
      continue;
    }
    if (cell->metrics.size() != sweepMetricNames().size()) {
      throw std::runtime_error(fmt::format("stored run has {} metrics, expected {}",
                                           cell->metrics.size(), sweepMetricNames().size()));
    }
    for (std::size_t i = 0; i < cell->metrics.size(); ++i) {
      j.metrics.emplace_back(sweepMetricNames()[i], cell->metrics[i]);
    }
    j.decisions = std::move(cell->decisions);
  }
  std::atomic<std::size_t> next{0}, done{jobs.size() - pending.size()};
  std::mutex report_mutex;
  auto worker = [&] {
    for (std::size_t p; (p = next.fetch_add(1)) < pending.size();) {
      const std::size_t k = pending[p];
      Job& j = jobs[k];
      const Fleet& f = fleets[j.density_index * o.seeds + j.seed];
      SteadyStateRecorder recorder;
      const bool sample = explained(j.mode);
      // Episode ids unique over the jobs pooled per (density, controller).
      const int base = static_cast<int>(k) * f.size();
      const policy::FleetStepHook hook = [&, base](const FleetSim& sim,
                                                   const policy::FleetController& c) {
        recorder.record(sim);
        if (sample) sampleDecisions(c, sim.state().step, o.xai_samples, base, j.decisions);
      };
      j.result = policy::runFleet(f, j.mode, hero.get(), deriveSeed(corridor.seed(), j.seed), hook,
                                  DetectionMode::kGrid, o.interceptors, adversary.get(),
                                  fleet_policy.get());
      j.metrics = metricList(j.result, recorder, o.steady_fraction);
      if (store.save) {
        SweepCell cell;
        for (const auto& [name, v] : j.metrics) cell.metrics.push_back(v);
        cell.decisions = j.decisions;
        store.save({j.density_index, j.seed, j.mode}, cell);
      }
      const std::size_t n = ++done;
      if (on_job) {
        std::lock_guard<std::mutex> lock(report_mutex);
        on_job({n, jobs.size(), o.densities[j.density_index], j.seed, j.mode, &j.result});
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  // Domino effect parameter: (conflicts - conflicts of "none") / conflicts of "none", on the
  // same fleet and seed; jobs are ordered (density, seed, controller).
  const auto none = std::find(o.modes.begin(), o.modes.end(), policy::AvoidanceMode::kNone);
  res.dep_reference = none != o.modes.end();
  if (res.dep_reference) {
    const std::size_t nm = o.modes.size(), none_at = none - o.modes.begin();
    const std::size_t conflicts = metricIndex("conflicts"), dep = metricIndex("dep");
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      const double ref = jobs[k - k % nm + none_at].metrics[conflicts].second;
      jobs[k].metrics[dep].second = ratio(jobs[k].metrics[conflicts].second - ref, ref);
    }
  }

  // Aggregate: mean and interval over seeds per (density, controller); XAI pooled over seeds.
  for (const Job& j : jobs) {
    res.runs.push_back({o.densities[j.density_index], j.seed, j.mode, j.metrics});
  }
  for (int d = 0; d < nd; ++d) {
    for (const auto m : o.modes) {
      SweepRow row;
      row.density = o.densities[d];
      row.mode = m;
      std::vector<std::vector<double>> samples(sweepMetricNames().size());
      std::vector<xai::Decision> pooled;
      for (const Job& j : jobs) {
        if (j.density_index != d || j.mode != m) continue;
        for (std::size_t i = 0; i < j.metrics.size(); ++i)
          samples[i].push_back(j.metrics[i].second);
        pooled.insert(pooled.end(), j.decisions.begin(), j.decisions.end());
      }
      for (std::size_t i = 0; i < samples.size(); ++i) {
        row.metrics.emplace_back(sweepMetricNames()[i], meanInterval(samples[i]));
      }
      if (m == policy::AvoidanceMode::kHero) {
        row.xai = score(*hero_model, std::move(pooled));
      } else if (policy::fleetPolicyMode(m)) {
        row.xai = score(*fleet_model, std::move(pooled));
      }
      res.rows.push_back(std::move(row));
    }
  }
  return res;
}

void writeSweepCsv(const SweepResult& result, std::ostream& out) {
  for (std::size_t r = 0; r < result.rows.size(); ++r) {
    const SweepRow& row = result.rows[r];
    if (r == 0) {
      out << "density,controller";
      for (const auto& [k, v] : row.metrics) out << "," << k << "," << k << "_lo," << k << "_hi";
      out << ",xai_decisions,decision_transparency,attribution_consistency,attention_first_"
             "intruder,"
             "top_attention_first_intruder,attribution_agreement\n";
    }
    out << row.density << "," << policy::avoidanceModeName(row.mode);
    for (const auto& [k, v] : row.metrics) {
      out << "," << fmt::format("{:.10g}", v.mean) << "," << csvValue(v.lo) << ","
          << csvValue(v.hi);
    }
    if (explained(row.mode)) {
      out << "," << row.xai.decisions << "," << fmt::format("{:.6g}", row.xai.transparency) << ","
          << fmt::format("{:.6g}", row.xai.consistency) << "," << csvValue(row.xai.attention_first)
          << "," << csvValue(row.xai.top_attention_first) << ","
          << csvValue(row.xai.attribution_agreement) << "\n";
    } else {
      out << ",,,,,,\n";
    }
  }
}

void writeSweepRunsCsv(const SweepResult& result, std::ostream& out) {
  out << "density,controller,seed";
  for (const std::string& k : sweepMetricNames()) out << "," << k;
  out << "\n";
  for (const SweepRun& run : result.runs) {
    out << run.density << "," << policy::avoidanceModeName(run.mode) << "," << run.seed;
    for (const auto& [k, v] : run.metrics) out << "," << fmt::format("{:.10g}", v);
    out << "\n";
  }
}

void writeSweepParametersCsv(const SweepResult& result, std::ostream& out) {
  out << "controller,parameter,value\n";
  for (const auto& [mode, list] : result.parameters) {
    for (const auto& [k, v] : list) {
      out << policy::avoidanceModeName(mode) << "," << k << "," << fmt::format("{:.10g}", v)
          << "\n";
    }
  }
}

nlohmann::json sweepJson(const SweepResult& result) {
  const SweepConfig& o = result.config;
  nlohmann::json out;
  out["format_version"] = kSweepFormatVersion;
  out["corridor"] = o.corridor;
  out["seeds"] = o.seeds;
  out["steady_fraction"] = o.steady_fraction;
  out["dep_reference"] = result.dep_reference ? nlohmann::json("none") : nlohmann::json(nullptr);
  out["policy"] = result.hero ? o.policy : "";
  out["fleet_policy"] = result.fleet ? o.fleet_policy : "";
  out["interceptors"] = policy::interceptorModeName(o.interceptors);
  out["adversary_policy"] = result.adversary ? o.adversary_policy : "";
  for (const auto& [mode, list] : result.parameters) {
    nlohmann::json& p = out["parameters"][policy::avoidanceModeName(mode)];
    p = nlohmann::json::object();
    for (const auto& [k, v] : list) p[k] = finiteOrNull(v);
  }
  for (const SweepRow& r : result.rows) {
    nlohmann::json row;
    row["density"] = r.density;
    row["controller"] = policy::avoidanceModeName(r.mode);
    for (const auto& [k, v] : r.metrics) {
      row[k] = finiteOrNull(v.mean);
      row[k + "_ci"] = std::isfinite(v.lo) && std::isfinite(v.hi)
                           ? nlohmann::json::array({v.lo, v.hi})
                           : nlohmann::json(nullptr);
    }
    if (explained(r.mode)) {
      row["xai_decisions"] = r.xai.decisions;
      row["decision_transparency"] = finiteOrNull(r.xai.transparency);
      row["attribution_consistency"] = finiteOrNull(r.xai.consistency);
    }
    if (policy::fleetPolicyMode(r.mode)) {
      row["attention_first_intruder"] = finiteOrNull(r.xai.attention_first);
      row["top_attention_first_intruder"] = finiteOrNull(r.xai.top_attention_first);
      row["attribution_agreement"] = finiteOrNull(r.xai.attribution_agreement);
    }
    out["rows"].push_back(row);
  }
  out["runs"] = nlohmann::json::array();
  for (const SweepRun& run : result.runs) {
    nlohmann::json j;
    j["density"] = run.density;
    j["seed"] = run.seed;
    j["controller"] = policy::avoidanceModeName(run.mode);
    for (const auto& [k, v] : run.metrics) j[k] = finiteOrNull(v);
    out["runs"].push_back(j);
  }
  return out;
}

}  // namespace utm::experiments
