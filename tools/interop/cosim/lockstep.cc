#include "tools/interop/cosim/lockstep.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace utm::cosim {
std::string FormatSeconds(double t) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", t);
  return buf;
}

void CheckStepLength(double ground_dt, double utm_dt) {
  if (std::abs(ground_dt - utm_dt) > 1e-9) {
    throw std::runtime_error("co-simulation: ground step length " + FormatSeconds(ground_dt) +
                             " s differs from the UTM step " + FormatSeconds(utm_dt) + " s");
  }
}

void CheckLockstep(std::int64_t step, double utm_time, double ground_time) {
  if (std::abs(utm_time - ground_time) > 1e-6) {
    throw std::runtime_error("co-simulation out of lockstep at step " + std::to_string(step) +
                             ": UTM time " + FormatSeconds(utm_time) + " s, ground time " +
                             FormatSeconds(ground_time) + " s");
  }
}

double MicrosSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace utm::cosim
