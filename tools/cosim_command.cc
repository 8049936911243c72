// `utm cosim SCENARIO --sumo-cfg FILE.sumocfg [--steps N]`: lockstep co-simulation of the UTM
// simulation with a real SUMO (started as `sumo --remote-port`, driven through libtraci): a
// co-simulation scenario (deliveries from SUMO vans) or a corridor fleet (its drones mirrored
// into SUMO as POIs). See docs/interop.md.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scenarios/file_kind.h"
#include "scenarios/text_diagnostics.h"
#include "tools/commands.h"
#include "tools/corridor_flight_cli.h"
#include "tools/experiments/json_text.h"
#include "tools/kind_hint.h"
#include "tools/loaded_corridor.h"

#ifdef UTM_HAVE_COSIM
#include "scenarios/scenario_error.h"
#include "tools/interop/cosim/backend_cosim.h"
#include "tools/interop/cosim/cosim_scenario.h"
#include "tools/interop/cosim/delivery_cosim.h"
#include "tools/interop/cosim/sumo_link.h"
#include "utm/fcd_writer.h"
#endif

namespace utm::tools {

namespace {

struct CosimOptions {
  std::string file;
  std::string sumo_cfg;
  std::optional<int> steps;
  std::string sumo_binary = "sumo";
  std::vector<std::string> sumo_args;
  std::optional<std::uint64_t> seed;
  std::string fcd_output;
  std::string report_json;
  CorridorFlightCli corridor;
};

#ifdef UTM_HAVE_COSIM

nlohmann::ordered_json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// The lockstep times per step and the per-step costs (step 0, the start, has no cost).
struct LockstepSummary {
  nlohmann::ordered_json lockstep = nlohmann::ordered_json::array();  ///< [step, utm t, ground t]
  nlohmann::ordered_json cost_us;                                     ///< means and medians [us]
  double utm_median = 0, ground_median = 0, exchange_median = 0;      ///< [us]
};

LockstepSummary summarize(const std::vector<cosim::LockstepRecord>& records) {
  LockstepSummary sum;
  std::vector<double> utm_us, ground_us, exchange_us;
  for (const cosim::LockstepRecord& r : records) {
    if (r.step > 0) {
      utm_us.push_back(r.utm_step_us);
      ground_us.push_back(r.ground_step_us);
      exchange_us.push_back(r.exchange_us);
    }
    sum.lockstep.push_back({r.step, r.utm_time, r.ground_time});
  }
  sum.utm_median = median(utm_us);
  sum.ground_median = median(ground_us);
  sum.exchange_median = median(exchange_us);
  sum.cost_us = {{"utm_step_mean", mean(utm_us)},      {"utm_step_median", sum.utm_median},
                 {"sumo_step_mean", mean(ground_us)},  {"sumo_step_median", sum.ground_median},
                 {"exchange_mean", mean(exchange_us)}, {"exchange_median", sum.exchange_median}};
  return sum;
}

/// Writes `report` to `path` (nothing when path is empty); returns the exit code.
int writeReport(const std::string& path, const nlohmann::ordered_json& report) {
  if (path.empty()) return kExitOk;
  std::ofstream out(path);
  out << experiments::jsonText(report, 1) << "\n";
  if (!out) {
    std::cerr << path << ": error: cannot write report\n";
    return kExitFailure;
  }
  return kExitOk;
}

cosim::SumoLinkOptions sumoOptions(const CosimOptions& opt, const std::string& cfg, double dt) {
  cosim::SumoLinkOptions so;
  so.binary = opt.sumo_binary;
  so.config = cfg;
  so.step_length = dt;
  so.extra_args = opt.sumo_args;
  return so;
}

/// A corridor fleet (flown as `utm serve` flies it) in lockstep with SUMO, its drones as POIs.
int runCorridorCosim(const CosimOptions& opt) {
  if (opt.sumo_cfg.empty()) {
    std::cerr << opt.file << ": error: a corridor co-simulation needs --sumo-cfg\n";
    return kExitBadInput;
  }
  if (!opt.fcd_output.empty()) {
    std::cerr << "utm cosim: error: --fcd-output is for co-simulation scenarios only\n";
    return kExitBadInput;
  }
  if (opt.steps && *opt.steps < 0) {
    std::cerr << "--steps must be >= 0 (got " << *opt.steps << ")\n";
    return kExitBadInput;
  }
  CorridorFlightOptions flight = toFlightOptions(opt.corridor);
  flight.seed = opt.seed;
  std::optional<LoadedCorridor> loaded = loadCorridorForFlight(opt.file, flight);
  if (!loaded) return kExitBadInput;
  const int steps = opt.steps.value_or(loaded->fleet.max_steps);
  nlohmann::ordered_json report;
  try {
    const std::unique_ptr<traci::FleetBackend> fleet = makeFleetBackend(*loaded, flight);
    cosim::SumoLink sumo(sumoOptions(opt, opt.sumo_cfg, fleet->DeltaT()));
    cosim::BackendCosim sim(*fleet, sumo);
    sim.Start();
    for (int k = 0; k < steps; ++k) sim.Step();
    sumo.Close();
    const LockstepSummary sum = summarize(sim.lockstep());
    report["corridor"] = opt.file;
    report["sumo_cfg"] = opt.sumo_cfg;
    report["dt"] = fleet->DeltaT();
    report["steps"] = steps;
    report["drones"] = fleet->fleet().size();
    report["peak_mirrored"] = sim.peakShown();
    report["lockstep"] = sum.lockstep;
    report["cost_us"] = sum.cost_us;
    std::cout << fmt::format(
        "cosim {}: {} steps of {} s in lockstep with SUMO; {} drones, up to {} mirrored as POIs\n"
        "  per step: UTM {:.1f} us, SUMO (libtraci) {:.1f} us, exchange {:.1f} us (medians)\n",
        opt.file, steps, fleet->DeltaT(), fleet->fleet().size(), sim.peakShown(), sum.utm_median,
        sum.ground_median, sum.exchange_median);
  } catch (const std::invalid_argument& e) {
    std::cerr << "utm cosim: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm cosim: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return writeReport(opt.report_json, report);
}

int runCosim(const CosimOptions& opt) {
  if (isCorridorFile(opt.file)) return runCorridorCosim(opt);
  cosim::CosimSetup setup;
  try {
    scenario::requireFileKind(scenario::readTextFile(opt.file), opt.file,
                              scenario::FileKind::kCosim);
    setup = cosim::loadCosimScenario(opt.file);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << loadErrorMessage(e) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  if (opt.steps && *opt.steps < 0) {
    std::cerr << "--steps must be >= 0 (got " << *opt.steps << ")\n";
    return kExitBadInput;
  }
  const std::string cfg = !opt.sumo_cfg.empty() ? opt.sumo_cfg : setup.sumo_cfg.string();
  if (cfg.empty()) {
    std::cerr << opt.file << ": error: no SUMO configuration (--sumo-cfg or sumo_cfg)\n";
    return kExitBadInput;
  }
  const int steps = opt.steps.value_or(setup.world.sim.max_steps);
  // The co-simulation runs as long as asked: the UTM episode must not time out before.
  setup.world.sim.max_steps = std::max(setup.world.sim.max_steps, steps + 1);
  const std::uint64_t seed = opt.seed.value_or(setup.world.seed);

  std::ofstream fcd_file;
  std::unique_ptr<FcdWriter> fcd;
  if (!opt.fcd_output.empty()) {
    fcd_file.open(opt.fcd_output);
    if (!fcd_file) {
      std::cerr << opt.fcd_output << ": error: cannot write FCD output\n";
      return kExitFailure;
    }
    fcd = std::make_unique<FcdWriter>(fcd_file);
  }
  nlohmann::ordered_json report;
  try {
    cosim::SumoLinkOptions so = sumoOptions(opt, cfg, setup.world.sim.dt);
    so.poi_type = setup.spec.poi_type();
    so.poi_layer = setup.spec.poi_layer();
    cosim::SumoLink sumo(so);
    cosim::DeliveryCosim sim(std::move(setup.world), std::move(setup.controllers),
                             std::move(setup.deliveries), sumo, seed);
    cosim::DeliveryCosim::StepObserver observer;
    if (fcd) {
      observer = [&fcd](const World& w, const SimState& st, double t) { fcd->writeStep(w, st, t); };
    }
    std::vector<nlohmann::ordered_json> poi_checks;
    auto checkPois = [&] {
      // Read the mirrored drones back from SUMO right after a launch.
      for (const cosim::LaunchRecord& l : sim.launches()) {
        if (std::abs(l.time - sim.time()) > 1e-9) continue;
        const auto p = sumo.PoiPosition(l.drone);
        poi_checks.push_back({{"drone", l.drone},
                              {"time", sim.time()},
                              {"poi", p ? vec(*p) : nlohmann::ordered_json(nullptr)}});
      }
    };
    sim.Start(observer);
    checkPois();
    for (int k = 0; k < steps; ++k) {
      sim.Step();
      checkPois();
    }
    sumo.Close();

    const LockstepSummary sum = summarize(sim.lockstep());
    report["scenario"] = setup.spec.name();
    report["sumo_cfg"] = cfg;
    report["dt"] = sim.world().sim.dt;
    report["steps"] = steps;
    report["lockstep"] = sum.lockstep;
    nlohmann::ordered_json launches = nlohmann::ordered_json::array();
    for (const cosim::LaunchRecord& l : sim.launches()) {
      launches.push_back({{"drone", l.drone},
                          {"vehicle", l.vehicle},
                          {"time", l.time},
                          {"vehicle_pos", vec(l.vehicle_pos)},
                          {"drone_pos", vec(l.drone_pos)}});
    }
    report["launches"] = launches;
    report["poi_checks"] = poi_checks;
    nlohmann::ordered_json recoveries = nlohmann::ordered_json::array();
    for (const cosim::RecoveryRecord& r : sim.recoveries()) {
      recoveries.push_back({{"drone", r.drone},
                            {"vehicle", r.vehicle},
                            {"time", r.time},
                            {"drone_pos", vec(r.drone_pos)},
                            {"vehicle_pos", vec(r.vehicle_pos)}});
    }
    report["recoveries"] = recoveries;
    nlohmann::ordered_json phases = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < sim.deliveries().size(); ++k) {
      phases[sim.world().agents[sim.deliveries()[k].drone].id] =
          cosim::deliveryPhaseName(sim.phase(static_cast<int>(k)));
    }
    report["phases"] = phases;
    report["cost_us"] = sum.cost_us;
    std::cout << fmt::format(
        "cosim {}: {} steps of {} s in lockstep with SUMO (t = {:.2f} s); {} launch(es), {} "
        "recovery(ies)\n  per step: UTM {:.1f} us, SUMO (libtraci) {:.1f} us, exchange {:.1f} us "
        "(medians)\n",
        setup.spec.name(), steps, sim.world().sim.dt, sim.time(), sim.launches().size(),
        sim.recoveries().size(), sum.utm_median, sum.ground_median, sum.exchange_median);
    for (auto it = phases.begin(); it != phases.end(); ++it) {
      std::cout << "  " << it.key() << ": " << it.value().get<std::string>() << "\n";
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "utm cosim: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm cosim: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (fcd) fcd->close();
  return writeReport(opt.report_json, report);
}

#else

int runCosim(const CosimOptions&) {
  std::cerr << "utm cosim: this build has no SUMO libtraci (install sumo and sumo-tools)\n";
  return kExitFailure;
}

#endif

}  // namespace

void addCosimCommand(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CosimOptions>();
  auto* cmd = app.add_subcommand("cosim", "Co-simulate a scenario in lockstep with SUMO");
  cmd->add_option("SCENARIO", opt->file,
                  "Co-simulation scenario (.cosim.pbtxt) or corridor scenario (.pbtxt)")
      ->required();
  cmd->add_option("--sumo-cfg", opt->sumo_cfg,
                  "SUMO configuration (default: the scenario's sumo_cfg)");
  cmd->add_option("--steps", opt->steps, "Steps to run (default: the UTM scenario's max_steps)");
  cmd->add_option("--sumo-binary", opt->sumo_binary, "sumo or sumo-gui")->capture_default_str();
  cmd->add_option("--sumo-arg", opt->sumo_args,
                  "Extra SUMO argument (repeatable, e.g. --sumo-arg=--fcd-output --sumo-arg=f.xml)")
      ->allow_extra_args(false);
  cmd->add_option("--seed", opt->seed, "Base seed (default: the UTM scenario's)");
  cmd->add_option("--fcd-output", opt->fcd_output, "Write SUMO FCD XML of the drones");
  cmd->add_option("--report-json", opt->report_json,
                  "Write lockstep times, launches, recoveries and per-step costs as JSON");
  addCorridorFlightOptions(*cmd, opt->corridor);
  cmd->callback([opt, &exit_code] { exit_code = runCosim(*opt); });
}

}  // namespace utm::tools
