// `utm serve SCENARIO`: the UTM simulation behind a TraCI server (SUMO's wire protocol), so
// SUMO's own clients (Python traci, libtraci) drive it: a three-agent scenario (SimBackend) or
// a corridor fleet (FleetBackend, flown as by `utm sweep`). See docs/interop.md.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>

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
  std::string fcd_output;
  traci::ServerOptions server;  ///< --port, --bind, --num-clients, the timeouts and caps
  CorridorFlightCli corridor;
};

/// Checked conversion of an integer option: the whole text is a decimal number in [lo, hi]
/// (no sign, fraction, exponent or trailing characters).
CLI::Validator wholeNumberIn(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) {
          return "expected a whole number in " + range + ", got '" + text + "'";
        }
        return {};
      },
      "INT in " + range);
}

/// Checked conversion of a duration option [s]: a finite decimal number in [0, hi].
CLI::Validator secondsIn(double hi) {
  const std::string range = "[0, " + std::to_string(static_cast<long long>(hi)) + "]";
  return CLI::Validator(
      [hi, range](std::string& text) -> std::string {
        double v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v) || v < 0 ||
            v > hi) {
          return "expected a number of seconds in " + range + ", got '" + text + "'";
        }
        return {};
      },
      "SECONDS in " + range);
}

/// Runs the server over `backend` until the clients leave; returns the server's counters.
traci::ServerStats serve(traci::Backend& backend, const ServeOptions& opt) {
  traci::Server server(backend, opt.server);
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
  traci::ServerOptions& so = opt->server;
  constexpr std::uint64_t kGiB = 1u << 30;
  constexpr std::uint64_t kAny = UINT32_MAX;
  constexpr double kDay = 86400.0;
  cmd->add_option("--port", so.port, "TCP port (0 = any free port; printed as LISTENING <port>)")
      ->check(wholeNumberIn(0, 65535))
      ->capture_default_str();
  cmd->add_option("--bind", so.bind_address, "IPv4 address to listen on")->capture_default_str();
  cmd->add_option("--num-clients", so.num_clients, "Clients to wait for (SUMO's --num-clients)")
      ->check(wholeNumberIn(1, 64))
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed,
                  "Base seed (default: the scenario's; as utm run --seed; corridors: the fleet "
                  "seed)");
  cmd->add_option("--idle-timeout", so.idle_timeout_s,
                  "Drop a stepping client silent this long [s] (0 = wait forever, as SUMO)")
      ->check(secondsIn(kDay))
      ->capture_default_str();
  cmd->add_option("--message-timeout", so.message_timeout_s,
                  "Drop a client whose started message is not complete within this time [s] (> 0)")
      ->check(secondsIn(kDay))
      ->capture_default_str();
  cmd->add_option("--connection-idle-timeout", so.connection_idle_timeout_s,
                  "Close a connection outside the lockstep (a late client that has not stepped) "
                  "idle this long [s] (0 = never)")
      ->check(secondsIn(kDay))
      ->capture_default_str();
  cmd->add_option("--max-clients", so.max_clients,
                  "Most simultaneous connections (>= --num-clients); more are refused at once")
      ->check(wholeNumberIn(1, 4096))
      ->capture_default_str();
  cmd->add_option("--max-message-bytes", so.max_message_bytes,
                  "Largest message [bytes]; a longer one is answered with an error and skipped")
      ->check(wholeNumberIn(64, kGiB))
      ->capture_default_str();
  cmd->add_option("--max-receive-buffer", so.max_receive_buffer_bytes,
                  "Most bytes buffered from one client [bytes] (>= --max-message-bytes)")
      ->check(wholeNumberIn(64, kGiB))
      ->capture_default_str();
  cmd->add_option("--max-send-buffer", so.max_send_buffer_bytes,
                  "Most unread answer bytes per client [bytes]; a client past it is dropped")
      ->check(wholeNumberIn(1024, kGiB))
      ->capture_default_str();
  cmd->add_option("--max-commands", so.max_commands_per_message,
                  "Most commands run from one message; the rest get an error")
      ->check(wholeNumberIn(1, kAny))
      ->capture_default_str();
  cmd->add_option("--max-subscriptions", so.max_subscriptions_per_client,
                  "Most subscriptions (variable and context) per client")
      ->check(wholeNumberIn(1, kAny))
      ->capture_default_str();
  cmd->add_option("--max-string-bytes", so.max_string_bytes,
                  "Longest string (id, key, value) in a request [bytes]")
      ->check(wholeNumberIn(1, kGiB))
      ->capture_default_str();
  cmd->add_option("--max-list-items", so.max_list_items,
                  "Most items of a list or compound in a request")
      ->check(wholeNumberIn(1, kAny))
      ->capture_default_str();
  cmd->add_option("--max-parameter-bytes", so.max_parameter_bytes,
                  "Most bytes of vehicle parameters (keys + values) stored")
      ->check(wholeNumberIn(1, kAny))
      ->capture_default_str();
  cmd->add_option("--fcd-output", opt->fcd_output,
                  "Write SUMO FCD XML of the served episode (three-agent scenarios)");
  addCorridorFlightOptions(*cmd, opt->corridor);
  cmd->callback([opt, &exit_code] {
    try {
      traci::ValidateServerOptions(opt->server);  // before loading: options that clash
    } catch (const std::invalid_argument& e) {
      std::cerr << "utm serve: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    exit_code = serveScenario(*opt);
  });
}

}  // namespace utm::tools
