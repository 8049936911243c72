#include "tools/interop/cosim/backend_cosim.h"

#include <algorithm>
#include <stdexcept>

#include "tools/interop/cosim/lockstep.h"

namespace utm::cosim {

using Clock = std::chrono::steady_clock;

BackendCosim::BackendCosim(traci::Backend& backend, GroundSim& ground)
    : backend_(backend), ground_(ground) {}

void BackendCosim::Start() {
  if (started_) throw std::logic_error("BackendCosim::Start called twice");
  started_ = true;
  CheckStepLength(ground_.DeltaT(), backend_.DeltaT());
  time0_ = ground_.Time() - backend_.Time();  // the ground may start later than 0 s
  lockstep_.push_back({0, backend_.Time(), ground_.Time(), 0.0, 0.0, 0.0});
}

void BackendCosim::Step() {
  if (!started_) throw std::logic_error("BackendCosim::Step before Start");
  LockstepRecord r;
  auto t0 = Clock::now();
  backend_.Step();
  ++steps_;
  r.utm_step_us = MicrosSince(t0);
  t0 = Clock::now();
  ground_.Step();
  r.ground_step_us = MicrosSince(t0);
  r.step = steps_;
  r.utm_time = time0_ + backend_.Time();
  r.ground_time = ground_.Time();
  CheckLockstep(steps_, r.utm_time, r.ground_time);
  t0 = Clock::now();
  for (const std::string& id : backend_.ArrivedIds()) ground_.HideDrone(id);
  const std::vector<std::string> ids = backend_.VehicleIds();
  for (const std::string& id : ids) {
    if (const std::optional<traci::VehicleState> v = backend_.Vehicle(id)) {
      ground_.ShowDrone(id, v->position);
    }
  }
  shown_ = static_cast<int>(ids.size());
  peak_shown_ = std::max(peak_shown_, shown_);
  r.exchange_us = MicrosSince(t0);
  lockstep_.push_back(r);
}

}  // namespace utm::cosim
