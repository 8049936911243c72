// The lockstep checks every co-simulation makes (DeliveryCosim, BackendCosim): one shared step
// length, and both clocks equal after every step.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace utm::cosim {

/// Throws std::runtime_error naming both values when |ground_dt - utm_dt| > 1e-9 [s].
void CheckStepLength(double ground_dt, double utm_dt);
/// Throws std::runtime_error naming the step and both times when |utm_time - ground_time| >
/// 1e-6 [s].
void CheckLockstep(std::int64_t step, double utm_time, double ground_time);
/// A time or duration [s] for messages ("%.9g").
std::string FormatSeconds(double t);
/// Wall time since t0 [us].
double MicrosSince(std::chrono::steady_clock::time_point t0);

}  // namespace utm::cosim
