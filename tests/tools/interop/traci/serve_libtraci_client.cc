// serve_libtraci_client: drives `utm serve` with SUMO's C++ client library libtraci
// (unmodified). Session 1 (--port): steps N times and writes every drone's 3D position, angle
// and speed, read by getters ("get") and by a vehicle subscription ("sub"), as CSV rows
//   kind,time,id,x,y,z,angle,speed
// for serve_python_test.py to compare with `utm run --fcd-output`; checks id lists against the
// departed/arrived lists of a simulation subscription. Session 2 (--port2): moveToXY with the
// utm.external hand-over (the drone holds), release, an error reply, close.
// Exit status 0 = every in-client check passed.
#include <libsumo/libtraci.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <set>
#include <string>
#include <vector>

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    ++failures;
  }
}

double Dist(const libsumo::TraCIPosition& a, double x, double y, double z) {
  return std::sqrt((a.x - x) * (a.x - x) + (a.y - y) * (a.y - y) + (a.z - z) * (a.z - z));
}

void Session1(int port, int steps, const std::string& out_path) {
  const auto version = libtraci::Simulation::init(port, 10, "127.0.0.1");
  Check(version.first == 20, "TraCI version");
  const double dt = libtraci::Simulation::getDeltaT();
  std::ofstream out(out_path);
  out << std::setprecision(17);
  std::vector<std::string> ids = libtraci::Vehicle::getIDList();
  Check(!ids.empty(), "drones at t=0");
  std::set<std::string> present(ids.begin(), ids.end());
  for (const std::string& id : ids) {
    Check(libtraci::Vehicle::getVehicleClass(id) == "custom1", "vClass custom1");
  }
  libtraci::Simulation::subscribe(std::vector<int>{
      libsumo::VAR_TIME, libsumo::VAR_DEPARTED_VEHICLES_IDS, libsumo::VAR_ARRIVED_VEHICLES_IDS});
  const std::string sub_id = ids.front();
  libtraci::Vehicle::subscribe(
      sub_id, std::vector<int>{libsumo::VAR_POSITION3D, libsumo::VAR_SPEED, libsumo::VAR_ANGLE});
  for (int step = 1; step <= steps; ++step) {
    libtraci::Simulation::step();
    const double t = libtraci::Simulation::getTime();
    Check(std::abs(t - step * dt) < 1e-9, "time after step " + std::to_string(step));
    const libsumo::TraCIResults sim = libtraci::Simulation::getSubscriptionResults();
    const auto departed = std::dynamic_pointer_cast<libsumo::TraCIStringList>(
        sim.at(libsumo::VAR_DEPARTED_VEHICLES_IDS));
    const auto arrived = std::dynamic_pointer_cast<libsumo::TraCIStringList>(
        sim.at(libsumo::VAR_ARRIVED_VEHICLES_IDS));
    Check(departed && arrived, "simulation subscription results");
    if (departed) present.insert(departed->value.begin(), departed->value.end());
    if (arrived) {
      for (const std::string& a : arrived->value) Check(present.erase(a) == 1, "arrived " + a);
    }
    ids = libtraci::Vehicle::getIDList();
    Check(std::set<std::string>(ids.begin(), ids.end()) == present,
          "id list at step " + std::to_string(step));
    Check(libtraci::Vehicle::getIDCount() == static_cast<int>(ids.size()), "id count");
    for (const std::string& id : ids) {
      const libsumo::TraCIPosition p = libtraci::Vehicle::getPosition3D(id);
      out << "get," << t << "," << id << "," << p.x << "," << p.y << "," << p.z << ","
          << libtraci::Vehicle::getAngle(id) << "," << libtraci::Vehicle::getSpeed(id) << "\n";
    }
    const libsumo::TraCIResults res = libtraci::Vehicle::getSubscriptionResults(sub_id);
    if (present.count(sub_id) && !res.empty()) {
      const auto p =
          std::dynamic_pointer_cast<libsumo::TraCIPosition>(res.at(libsumo::VAR_POSITION3D));
      const auto speed =
          std::dynamic_pointer_cast<libsumo::TraCIDouble>(res.at(libsumo::VAR_SPEED));
      const auto angle =
          std::dynamic_pointer_cast<libsumo::TraCIDouble>(res.at(libsumo::VAR_ANGLE));
      Check(p && speed && angle, "vehicle subscription types");
      if (p && speed && angle) {
        out << "sub," << t << "," << sub_id << "," << p->x << "," << p->y << "," << p->z << ","
            << angle->value << "," << speed->value << "\n";
      }
    }
  }
  libtraci::Simulation::close();
}

void Session2(int port) {
  libtraci::Simulation::init(port, 10, "127.0.0.1");
  for (int k = 0; k < 5; ++k) libtraci::Simulation::step();
  const std::vector<std::string> ids = libtraci::Vehicle::getIDList();
  Check(ids.size() >= 2, "drones after 5 steps");
  if (ids.size() >= 2) {
    const std::string& ext = ids[0];
    libtraci::Vehicle::setParameter(ext, "utm.external", "1");
    Check(libtraci::Vehicle::getParameter(ext, "utm.external") == "1", "utm.external");
    const libsumo::TraCIPosition p0 = libtraci::Vehicle::getPosition3D(ext);
    libtraci::Vehicle::moveToXY(ext, "", 0, p0.x + 2.0, p0.y + 1.0, libsumo::INVALID_DOUBLE_VALUE,
                                2);
    Check(Dist(libtraci::Vehicle::getPosition3D(ext), p0.x + 2, p0.y + 1, p0.z) < 1e-9,
          "moveToXY applied");
    for (int k = 0; k < 3; ++k) {
      libtraci::Simulation::step();
      Check(Dist(libtraci::Vehicle::getPosition3D(ext), p0.x + 2, p0.y + 1, p0.z) < 1e-9,
            "external drone holds");
    }
    Check(libtraci::Vehicle::getSpeed(ext) < 1e-9, "held drone speed 0");
    libtraci::Vehicle::setParameter(ext, "utm.external", "0");
    libtraci::Simulation::step();
    const std::vector<std::string> now = libtraci::Vehicle::getIDList();
    if (std::find(now.begin(), now.end(), ext) != now.end()) {
      const double d = Dist(libtraci::Vehicle::getPosition3D(ext), p0.x + 2, p0.y + 1, p0.z);
      Check(d > 0.1 && d < 0.76, "released drone flies with its policy");
    }
    bool refused = false;
    try {
      libtraci::Vehicle::moveToXY(ids[1], "", 0, 1e6, 1e6, libsumo::INVALID_DOUBLE_VALUE, 2);
    } catch (const libsumo::TraCIException&) {
      refused = true;
    }
    Check(refused, "moveToXY outside the airspace refused");
    libtraci::Simulation::step();
  }
  libtraci::Simulation::close();
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  int port = 0, port2 = 0, steps = 100;
  std::string out = "libtraci.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--port") {
      port = std::stoi(argv[i + 1]);
    } else if (a == "--port2") {
      port2 = std::stoi(argv[i + 1]);
    } else if (a == "--steps") {
      steps = std::stoi(argv[i + 1]);
    } else if (a == "--out") {
      out = argv[i + 1];
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (port <= 0) {
    std::fprintf(stderr, "usage: %s --port P [--port2 P2] [--steps N] [--out F.csv]\n", argv[0]);
    return 2;
  }
  try {
    Session1(port, steps, out);
    if (port2 > 0) Session2(port2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: exception %s\n", e.what());
    return 1;
  }
  if (failures > 0) {
    std::fprintf(stderr, "%d failure(s)\n", failures);
    return 1;
  }
  std::printf("libtraci client: PASS\n");
  return 0;
}
