// cosim_step_bench: per-step cost of driving SUMO for a co-simulation, in-process (libsumo) vs
// a `sumo --remote-port` process over TCP (libtraci). Each runs `steps` steps of `cfg` and per
// step reads the position of every vehicle (what the co-simulation exchange does). The two
// clients live in separate translation units (libsumo and libtraci headers must not meet).
#pragma once

#include <string>

namespace utm::cosim::bench {

/// Mean wall time per step [us] (step + position reads) with libsumo.
double libsumoMicrosPerStep(const std::string& cfg, int steps, double step_length);
/// Mean wall time per step [us] (step + position reads) with libtraci to a spawned `sumo`.
double libtraciMicrosPerStep(const std::string& cfg, int steps, double step_length);

}  // namespace utm::cosim::bench
