// usage: cosim_step_bench CFG.sumocfg [STEPS=2000] [STEP_LENGTH=0.1]
#include <cstdio>
#include <exception>
#include <string>

#include "step_bench.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CFG.sumocfg [steps] [step_length]\n", argv[0]);
    return 2;
  }
  const std::string cfg = argv[1];
  const int steps = argc > 2 ? std::stoi(argv[2]) : 2000;
  const double dt = argc > 3 ? std::stod(argv[3]) : 0.1;
  try {
    const double traci = utm::cosim::bench::libtraciMicrosPerStep(cfg, steps, dt);
    const double sumo = utm::cosim::bench::libsumoMicrosPerStep(cfg, steps, dt);
    std::printf("steps=%d libsumo_us_per_step=%.1f libtraci_us_per_step=%.1f\n", steps, sumo,
                traci);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
