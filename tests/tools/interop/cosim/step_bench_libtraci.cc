#include <libsumo/libtraci.h>

#include <chrono>
#include <string>

#include "step_bench.h"
#include "tools/interop/cosim/sumo_link.h"

namespace utm::cosim::bench {

double libtraciMicrosPerStep(const std::string& cfg, int steps, double step_length) {
  SumoLinkOptions o;
  o.config = cfg;
  o.step_length = step_length;
  SumoLink link(o);  // spawns sumo --remote-port and connects (libtraci)
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    link.Step();
    for (const std::string& id : libtraci::Vehicle::getIDList()) {
      sink += libtraci::Vehicle::getPosition(id, true).x;
    }
  }
  const double us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  link.Close();
  return sink == -1.0 ? 0.0 : us / steps;
}

}  // namespace utm::cosim::bench
