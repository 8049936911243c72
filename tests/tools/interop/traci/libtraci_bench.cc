// traci_libtraci_bench: TraCI round trips per second of the client loop
// "simulationStep + read one vehicle subscription" through SUMO's C++ libtraci, against
// utm_traci_testserver (LinearBackend) and optionally against a real `sumo --remote-port`.
// usage: traci_libtraci_bench --server PATH [--drones 100] [--steps 2000]
//                             [--sumo-cfg FILE.sumocfg] [--sumo-binary sumo]
// Prints one line per target: "libtraci <target> vehicles=<n> steps=<n> rt_per_s=<x>
// us_per_rt=<y>".
#include <libsumo/libtraci.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/tools/interop/traci/spawn_server.h"

namespace {

/// A free loopback port for sumo (which cannot report an ephemeral one).
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    throw std::runtime_error("bind failed");
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

void InitWithRetry(int port) {
  for (int i = 0; i < 200; ++i) {
    try {
      libtraci::Simulation::init(port, 0, "127.0.0.1");
      return;
    } catch (const std::exception&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  throw std::runtime_error("cannot connect to port " + std::to_string(port));
}

/// Steps until `vehicles` are in the simulation (or 600 steps), subscribes to the first one,
/// then times `steps` iterations of step + getSubscriptionResults.
void Measure(const std::string& target, int steps, int vehicles) {
  for (int i = 0; i < 600 && libtraci::Vehicle::getIDCount() < vehicles; ++i) {
    libtraci::Simulation::step();
  }
  const int present = libtraci::Vehicle::getIDCount();
  const std::vector<std::string> ids = libtraci::Vehicle::getIDList();
  if (ids.empty()) throw std::runtime_error(target + ": no vehicle to subscribe to");
  libtraci::Vehicle::subscribe(ids.front(), {libsumo::VAR_POSITION3D, libsumo::VAR_SPEED});
  std::size_t results = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    libtraci::Simulation::step();
    results += libtraci::Vehicle::getSubscriptionResults(ids.front()).size();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (results != 2u * static_cast<std::size_t>(steps)) {
    throw std::runtime_error(target + ": subscription results missing");
  }
  std::printf("libtraci %s vehicles=%d steps=%d rt_per_s=%.0f us_per_rt=%.1f\n", target.c_str(),
              present, steps, steps / s, 1e6 * s / steps);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  std::string server_path, sumo_cfg, sumo_binary = "sumo";
  int drones = 100, steps = 2000;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--server")
      server_path = argv[i + 1];
    else if (a == "--drones")
      drones = std::stoi(argv[i + 1]);
    else if (a == "--steps")
      steps = std::stoi(argv[i + 1]);
    else if (a == "--sumo-cfg")
      sumo_cfg = argv[i + 1];
    else if (a == "--sumo-binary")
      sumo_binary = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (server_path.empty()) {
    std::fprintf(stderr, "usage: %s --server PATH [--drones N] [--steps N] [--sumo-cfg F]\n",
                 argv[0]);
    return 2;
  }
  try {
    {
      utm::traci::testing::ServerProcess server(
          {server_path, "--port", "0", "--drones", std::to_string(drones)}, true);
      InitWithRetry(server.port());
      Measure("utm_traci_testserver", steps, drones);
      libtraci::Simulation::close();
      server.Wait(std::chrono::seconds(10));
    }
    if (!sumo_cfg.empty()) {
      const int port = FreePort();
      utm::traci::testing::ServerProcess sumo(
          {sumo_binary, "-c", sumo_cfg, "--remote-port", std::to_string(port), "--no-step-log",
           "--no-warnings", "--duration-log.disable"},
          false);
      InitWithRetry(port);
      Measure("sumo", steps, drones);
      libtraci::Simulation::close();
      sumo.Wait(std::chrono::seconds(10));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "traci_libtraci_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
