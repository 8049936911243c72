// `utm serve SCENARIO`: the UTM simulation behind a TraCI server (SUMO's wire protocol), so
// SUMO's own clients (Python traci, libtraci) drive it: a three-agent scenario (SimBackend) or
// a corridor fleet (FleetBackend, flown as by `utm sweep`). See docs/interop.md.
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "tools/commands.h"
#include "tools/corridor_flight_cli.h"
#include "tools/interop/traci/server.h"
#include "tools/interop/traci/sim_backend.h"
#include "tools/loaded_corridor.h"
#include "tools/loaded_scenario.h"
#include "utm/fcd_writer.h"

namespace utm::tools {

namespace {

struct ServeOptions {
  std::string file;
  std::optional<std::uint64_t> seed;
  int port = 8813;
  std::string bind = "127.0.0.1";
  int num_clients = 1;
  double idle_timeout_s = 0.0;
  std::string fcd_output;
  CorridorFlightCli corridor;
};

traci::ServerOptions serverOptions(const ServeOptions& opt) {
  traci::ServerOptions so;
  so.port = opt.port;
  so.bind_address = opt.bind;
  so.num_clients = opt.num_clients;
  so.idle_timeout_s = opt.idle_timeout_s;
  return so;
}

/// Runs the server over `backend` until the clients leave; returns the server's counters.
traci::ServerStats serve(traci::Backend& backend, const ServeOptions& opt) {
  traci::Server server(backend, serverOptions(opt));
  // First stdout line: the bound port (useful with --port 0).
  std::cout << "LISTENING " << server.port() << std::endl;
  server.Run();
  return server.stats();
}

int serveCorridor(const ServeOptions& opt) {
  if (!opt.fcd_output.empty()) {
    std::cerr << "utm serve: error: --fcd-output is for three-agent scenarios only\n";
    return kExitBadInput;
  }
  CorridorFlightOptions flight = toFlightOptions(opt.corridor);
  flight.seed = opt.seed;
  std::optional<LoadedCorridor> loaded = loadCorridorForFlight(opt.file, flight);
  if (!loaded) return kExitBadInput;
  try {
    const std::unique_ptr<traci::FleetBackend> backend = makeFleetBackend(*loaded, flight);
    const traci::ServerStats st = serve(*backend, opt);
    std::cerr << "utm serve: " << st.accepted << " connection(s), " << st.steps
              << " step(s), t = " << backend->Time() << " s, " << backend->fleet().size()
              << " drone(s), peak airborne " << backend->sim().peakAirborne() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "utm serve: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm serve: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

int serveScenario(const ServeOptions& opt) {
  if (isCorridorFile(opt.file)) return serveCorridor(opt);
  std::optional<LoadedScenario> loaded = loadForSimulation(opt.file);
  if (!loaded) return kExitBadInput;
  World& world = loaded->world;
  std::vector<std::unique_ptr<policy::Controller>>& controllers = loaded->controllers;
  const std::uint64_t seed = opt.seed.value_or(world.seed);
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
  try {
    traci::SimBackend backend(std::move(world), std::move(controllers), seed);
    if (fcd) {
      backend.SetStepObserver(
          [&fcd](const World& w, const SimState& st, double time) { fcd->writeStep(w, st, time); });
    }
    const traci::ServerStats st = serve(backend, opt);
    std::cerr << "utm serve: " << st.accepted << " connection(s), " << st.steps
              << " step(s), t = " << backend.Time() << " s, episode "
              << episodeStatusName(backend.state().outcome) << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "utm serve: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm serve: error: " << e.what() << "\n";
    return kExitFailure;
  }
  if (fcd) {
    fcd->close();
    if (!fcd_file) {
      std::cerr << opt.fcd_output << ": error: cannot write FCD output\n";
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace

void addServeCommand(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<ServeOptions>();
  auto* cmd = app.add_subcommand("serve", "Serve a scenario to SUMO TraCI clients (TraCI 20)");
  cmd->add_option("SCENARIO", opt->file, "Three-agent or corridor scenario file (.pbtxt)")
      ->required();
  cmd->add_option("--port", opt->port, "TCP port (0 = any free port; printed as LISTENING <port>)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--bind", opt->bind, "IPv4 address to listen on")->capture_default_str();
  cmd->add_option("--num-clients", opt->num_clients, "Clients to wait for (SUMO's --num-clients)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed,
                  "Base seed (default: the scenario's; as utm run --seed; corridors: the fleet "
                  "seed)");
  cmd->add_option("--idle-timeout", opt->idle_timeout_s,
                  "Drop a stepping client silent this long [s] (0 = wait forever, as SUMO)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fcd-output", opt->fcd_output,
                  "Write SUMO FCD XML of the served episode (three-agent scenarios)");
  addCorridorFlightOptions(*cmd, opt->corridor);
  cmd->callback([opt, &exit_code] { exit_code = serveScenario(*opt); });
}

}  // namespace utm::tools
