// utm_traci_testserver: the TraCI server over the LinearBackend test double, for client tests
// and benchmarks. Prints "LISTENING <port>" on stdout once it accepts connections.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "tests/tools/interop/traci/linear_backend.h"
#include "tools/interop/traci/server.h"

namespace {

void Usage() {
  std::cerr << "usage: utm_traci_testserver [--port P] [--bind ADDR] [--num-clients N]\n"
               "  [--drones N] [--dt S] [--message-timeout S] [--idle-timeout S]\n";
}

}  // namespace

int main(int argc, char** argv) {
  utm::traci::ServerOptions options;
  options.port = 0;
  int drones = 10;
  double dt = 0.1;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument("missing value after " + arg);
        return argv[++i];
      };
      if (arg == "--port") {
        options.port = std::stoi(value());
      } else if (arg == "--bind") {
        options.bind_address = value();
      } else if (arg == "--num-clients") {
        options.num_clients = std::stoi(value());
      } else if (arg == "--drones") {
        drones = std::stoi(value());
      } else if (arg == "--dt") {
        dt = std::stod(value());
      } else if (arg == "--message-timeout") {
        options.message_timeout_s = std::stod(value());
      } else if (arg == "--idle-timeout") {
        options.idle_timeout_s = std::stod(value());
      } else {
        Usage();
        throw std::invalid_argument("unknown argument '" + arg + "'");
      }
    }
    if (drones < 0 || !(dt > 0)) throw std::invalid_argument("need drones >= 0 and dt > 0");
    utm::traci::testing::LinearBackend backend(drones, dt);
    utm::traci::Server server(backend, options);
    std::cout << "LISTENING " << server.port() << std::endl;
    server.Run();
    const utm::traci::ServerStats s = server.stats();
    std::cerr << "utm_traci_testserver: accepted " << s.accepted << ", messages " << s.messages
              << ", steps " << s.steps << ", dropped " << s.dropped_bad_length << "/"
              << s.dropped_timeout << "/" << s.dropped_socket_error << "\n";
  } catch (const std::exception& e) {
    std::cerr << "utm_traci_testserver: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
