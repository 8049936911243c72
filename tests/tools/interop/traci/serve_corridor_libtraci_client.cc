// serve_corridor_libtraci_client: drives `utm serve CORRIDOR.pbtxt` with SUMO's C++ client
// library libtraci (unmodified) for --steps steps: the departed / arrived lists of a simulation
// subscription reproduce Vehicle::getIDList() at every step, at least --min-vehicles vehicles
// are seen, and a vehicle context subscription (50 m, VAR_POSITION3D) around one drone returns
// exactly the drones whose getPosition3D lies within 50 m of it (3-D distance, ego included).
// Exit status 0 = every check passed.
#include <libsumo/libtraci.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

constexpr double kRange = 50.0;
int failures = 0;

void Check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    ++failures;
  }
}

std::vector<std::string> StringList(const libsumo::TraCIResults& r, int var) {
  const auto it = r.find(var);
  if (it == r.end()) return {};
  const auto list = std::dynamic_pointer_cast<libsumo::TraCIStringList>(it->second);
  return list ? list->value : std::vector<std::string>{};
}

void Session(int port, int steps, int min_vehicles) {
  libtraci::Simulation::init(port, 10, "127.0.0.1");
  libtraci::Simulation::subscribe(
      std::vector<int>{libsumo::VAR_DEPARTED_VEHICLES_IDS, libsumo::VAR_ARRIVED_VEHICLES_IDS});
  std::set<std::string> present, seen;
  std::string ego;
  int context_checks = 0;
  for (int step = 0; step < steps; ++step) {
    libtraci::Simulation::step();
    const libsumo::TraCIResults sim = libtraci::Simulation::getSubscriptionResults();
    for (const std::string& d : StringList(sim, libsumo::VAR_DEPARTED_VEHICLES_IDS)) {
      Check(present.insert(d).second, "departed twice: " + d);
      seen.insert(d);
    }
    for (const std::string& a : StringList(sim, libsumo::VAR_ARRIVED_VEHICLES_IDS)) {
      Check(present.erase(a) == 1, "arrived without being present: " + a);
    }
    const std::vector<std::string> ids = libtraci::Vehicle::getIDList();
    Check(std::set<std::string>(ids.begin(), ids.end()) == present,
          "step " + std::to_string(step) + ": getIDList differs from departed - arrived");
    std::map<std::string, libsumo::TraCIPosition> pos;
    for (const std::string& id : ids) pos[id] = libtraci::Vehicle::getPosition3D(id);
    if (!ego.empty() && pos.contains(ego)) {
      std::set<std::string> want;
      const libsumo::TraCIPosition& e = pos[ego];
      for (const auto& [id, p] : pos) {
        if (std::hypot(p.x - e.x, p.y - e.y, p.z - e.z) <= kRange) want.insert(id);
      }
      std::set<std::string> got;
      for (const auto& [id, vars] : libtraci::Vehicle::getContextSubscriptionResults(ego)) {
        got.insert(id);
      }
      Check(got == want, "step " + std::to_string(step) + ": context subscription around " + ego);
      ++context_checks;
    } else if (!ids.empty()) {
      ego = ids.front();
      libtraci::Vehicle::subscribeContext(ego, libsumo::CMD_GET_VEHICLE_VARIABLE, kRange,
                                          std::vector<int>{libsumo::VAR_POSITION3D});
    }
  }
  Check(
      static_cast<int>(seen.size()) >= min_vehicles,
      "saw " + std::to_string(seen.size()) + " vehicles, want >= " + std::to_string(min_vehicles));
  Check(context_checks >= steps / 2, "context checks: " + std::to_string(context_checks));
  std::printf("libtraci corridor: %zu vehicles seen, %d context checks\n", seen.size(),
              context_checks);
  libtraci::Simulation::close();
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  int port = 0, steps = 300, min_vehicles = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int value = std::atoi(argv[i + 1]);
    if (flag == "--port") port = value;
    if (flag == "--steps") steps = value;
    if (flag == "--min-vehicles") min_vehicles = value;
  }
  if (port <= 0) {
    std::fprintf(stderr, "usage: serve_corridor_libtraci_client --port P [--steps N]\n");
    return 2;
  }
  try {
    Session(port, steps, min_vehicles);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s\n", e.what());
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
