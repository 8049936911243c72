#include <libsumo/libsumo.h>

#include <chrono>
#include <string>

#include "step_bench.h"

namespace utm::cosim::bench {

double libsumoMicrosPerStep(const std::string& cfg, int steps, double step_length) {
  libsumo::Simulation::load({"-c", cfg, "--step-length", std::to_string(step_length),
                             "--no-step-log", "true", "--duration-log.disable", "true"});
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    libsumo::Simulation::step();
    for (const std::string& id : libsumo::Vehicle::getIDList()) {
      sink += libsumo::Vehicle::getPosition(id, true).x;
    }
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  libsumo::Simulation::close();
  return sink == -1.0 ? 0.0 : us / steps;
}

}  // namespace utm::cosim::bench
