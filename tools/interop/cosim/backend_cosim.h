// Lockstep co-simulation of any TraCI backend (e.g. a corridor fleet, traci::FleetBackend)
// with a ground simulation (SUMO through SumoLink): both advance one shared step at a time and
// every drone in the backend's simulation is mirrored into the ground simulation as a point of
// interest (shown when it departs, moved every step, hidden when it arrives). There is no
// interaction beyond the mirroring (no launches from vehicles: that is DeliveryCosim's job).
#pragma once

#include <cstdint>
#include <vector>

#include "tools/interop/cosim/delivery_cosim.h"
#include "tools/interop/cosim/ground_sim.h"
#include "tools/interop/traci/backend.h"

namespace utm::cosim {

class BackendCosim {
 public:
  /// `backend` and `ground` must outlive this.
  BackendCosim(traci::Backend& backend, GroundSim& ground);

  /// Checks the shared step length (|ground dt - backend dt| <= 1e-9, else std::runtime_error)
  /// and that both clocks start together. Call once before Step().
  void Start();
  /// One lockstep step: backend step, ground step, then the times must agree (|diff| <= 1e-6 s,
  /// else std::runtime_error); then the mirroring (arrived drones hidden, the others shown at
  /// their position).
  void Step();

  /// Drones mirrored now, and the most mirrored at once so far.
  int shown() const { return shown_; }
  int peakShown() const { return peak_shown_; }
  /// Times and costs of every step (LockstepRecord::exchange_us = mirroring).
  const std::vector<LockstepRecord>& lockstep() const { return lockstep_; }

 private:
  traci::Backend& backend_;
  GroundSim& ground_;
  double time0_ = 0.0;
  std::int64_t steps_ = 0;
  bool started_ = false;
  int shown_ = 0;
  int peak_shown_ = 0;
  std::vector<LockstepRecord> lockstep_;
};

}  // namespace utm::cosim
