// traci_libtraci_client: drives utm_traci_testserver with SUMO's C++ client library libtraci
// (unmodified): 100 steps with position3D checked against the LinearBackend trajectory,
// moveToXY, the utm.external switch, vehicle and simulation subscriptions, an error reply, close.
// usage: traci_libtraci_client PATH/TO/utm_traci_testserver     (exit status 0 = pass)
#include <libsumo/libtraci.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include "tests/tools/interop/traci/linear_backend.h"
#include "tests/tools/interop/traci/spawn_server.h"

namespace {

using utm::traci::testing::LinearBackend;
constexpr double kDt = 0.1;
constexpr int kDrones = 10;

int failures = 0;

void Check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    ++failures;
  }
}

utm::Vec3 Expected(int i, int step) {
  const int depart = i % 3 + 1;
  return LinearBackend::StartOf(i) + LinearBackend::VelocityOf(i) * (step * kDt - depart * kDt);
}

bool Near(const libsumo::TraCIPosition& p, const utm::Vec3& q) {
  return std::abs(p.x - q.x()) < 1e-9 && std::abs(p.y - q.y()) < 1e-9 &&
         std::abs(p.z - q.z()) < 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s PATH/TO/utm_traci_testserver\n", argv[0]);
    return 2;
  }
  std::signal(SIGPIPE, SIG_IGN);
  try {
    utm::traci::testing::ServerProcess server(
        {argv[1], "--port", "0", "--drones", std::to_string(kDrones), "--dt", "0.1"}, true);
    const auto version = libtraci::Simulation::init(server.port(), 10, "127.0.0.1");
    Check(version.first == 20, "TraCI version");
    Check(libtraci::Simulation::getDeltaT() == kDt, "deltaT");
    libtraci::Simulation::subscribe(
        std::vector<int>{libsumo::VAR_TIME, libsumo::VAR_DEPARTED_VEHICLES_IDS});
    int departed = 0;
    int sub_checks = 0;
    for (int step = 1; step <= 100; ++step) {
      libtraci::Simulation::step();
      const libsumo::TraCIResults sim = libtraci::Simulation::getSubscriptionResults();
      Check(sim.count(libsumo::VAR_TIME) == 1, "simulation subscription has time");
      if (sim.count(libsumo::VAR_TIME) == 1) {
        const auto* t = dynamic_cast<const libsumo::TraCIDouble*>(sim.at(libsumo::VAR_TIME).get());
        Check(t != nullptr && std::abs(t->value - step * kDt) < 1e-9, "subscribed time");
      }
      if (sim.count(libsumo::VAR_DEPARTED_VEHICLES_IDS) == 1) {
        const auto* ids = dynamic_cast<const libsumo::TraCIStringList*>(
            sim.at(libsumo::VAR_DEPARTED_VEHICLES_IDS).get());
        if (ids != nullptr) departed += static_cast<int>(ids->value.size());
      }
      if (step == 1) {
        libtraci::Vehicle::subscribe("d0", {libsumo::VAR_POSITION3D, libsumo::VAR_SPEED});
      } else {
        const libsumo::TraCIResults r = libtraci::Vehicle::getSubscriptionResults("d0");
        const auto it = r.find(libsumo::VAR_POSITION3D);
        if (it != r.end()) {
          const auto* p = dynamic_cast<const libsumo::TraCIPosition*>(it->second.get());
          Check(p != nullptr && Near(*p, Expected(0, step)), "subscribed position3D of d0");
          ++sub_checks;
        }
      }
      for (const std::string& id : libtraci::Vehicle::getIDList()) {
        const int i = std::stoi(id.substr(1));
        if (i == 2 && step > 50) continue;  // moved below
        if (i == 4 && step > 60) continue;  // externally controlled below
        Check(Near(libtraci::Vehicle::getPosition3D(id), Expected(i, step)),
              "position3D of " + id + " at step " + std::to_string(step));
      }
      if (step == 50) {
        const double z = Expected(2, step).z();
        libtraci::Vehicle::moveToXY("d2", "", 0, 500.0, 600.0, 45.0, 2);
        Check(Near(libtraci::Vehicle::getPosition3D("d2"), utm::Vec3(500.0, 600.0, z)),
              "moveToXY read back");
        Check(libtraci::Vehicle::getAngle("d2") == 45.0, "moveToXY angle");
      }
      if (step == 60) {
        libtraci::Vehicle::setParameter("d4", "utm.external", "1");
        Check(libtraci::Vehicle::getParameter("d4", "utm.external") == "1", "external");
      }
      if (step > 60) {
        const utm::Vec3 held = Expected(4, 60);
        Check(Near(libtraci::Vehicle::getPosition3D("d4"), held), "external drone holds");
        Check(libtraci::Vehicle::getSpeed("d4") == 0.0, "external drone speed");
      }
    }
    Check(sub_checks == 99, "99 subscription results, got " + std::to_string(sub_checks));
    Check(departed == kDrones, "departed count " + std::to_string(departed));
    Check(libtraci::Vehicle::getIDCount() == kDrones - 2, "id count");
    Check(libtraci::Vehicle::getTypeID("d0") == "quadcopter", "type id");
    Check(libtraci::Vehicle::getRouteID("d5") == "route_d5", "route id");
    Check(libtraci::Simulation::getMinExpectedNumber() == kDrones - 2, "min expected");
    bool threw = false;
    try {
      libtraci::Vehicle::getPosition3D("nope");
    } catch (const libsumo::TraCIException&) {
      threw = true;
    }
    Check(threw, "unknown vehicle raises TraCIException");
    libtraci::Simulation::step(20.0);
    Check(std::abs(libtraci::Simulation::getTime() - 20.0) < 1e-9, "step to time 20");
    libtraci::Simulation::close();
    Check(server.Wait(std::chrono::seconds(10)) == 0, "server exits cleanly after close");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: exception %s\n", e.what());
    return 1;
  }
  if (failures == 0) std::printf("libtraci client: OK\n");
  return failures == 0 ? 0 : 1;
}
