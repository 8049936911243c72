// Lockstep delivery co-simulation: the UTM simulation and a ground simulation (SUMO) advance
// together with one shared step length. Ground vehicles (delivery vans) launch drones at their
// current position at a given time; a drone flies to its goal, waits there, and flies back to
// its van's current position to be recovered. Drones are mirrored into the ground simulation.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/controller.h"
#include "tools/interop/cosim/ground_sim.h"
#include "utm/rng.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::cosim {

/// One delivery, resolved against the World.
struct DeliverySpec {
  int drone = -1;            ///< index into World::agents; the agent must be a Friend
  std::string vehicle;       ///< ground vehicle id
  double launch_time_s = 0;  ///< launched at the first step with time >= this [s], >= 0
  bool recover = true;       ///< fly back to the vehicle after the dwell
  double dwell_s = 2.0;      ///< time on the ground at the goal [s], >= 0
};

/// Where a delivery is.
enum class DeliveryPhase : std::uint8_t {
  kWaiting,    ///< not launched yet (drone kScheduled, not shown)
  kOutbound,   ///< flying from the vehicle to the goal
  kOnGround,   ///< landed at the goal, dwelling
  kReturning,  ///< flying back to the vehicle's current position
  kRecovered,  ///< landed at the vehicle (or delivered, when recover is false)
  kFailed,     ///< crashed or deactivated
};

/// Name of a phase ("waiting", "outbound", ...).
const char* deliveryPhaseName(DeliveryPhase p);

/// A launch as it happened: the vehicle's position read from the ground simulation at `time`
/// and the drone's position right after it was placed there.
struct LaunchRecord {
  std::string drone, vehicle;
  double time = 0;  ///< [s]
  Vec3 vehicle_pos = Vec3::Zero();
  Vec3 drone_pos = Vec3::Zero();
};

/// A recovery (or, without recovery, a delivery) as it happened.
struct RecoveryRecord {
  std::string drone, vehicle;
  double time = 0;  ///< [s]
  Vec3 drone_pos = Vec3::Zero();
  Vec3 vehicle_pos = Vec3::Zero();  ///< last known vehicle position
};

/// Times of one lockstep step and what each side cost.
struct LockstepRecord {
  std::int64_t step = 0;
  double utm_time = 0;        ///< [s]
  double ground_time = 0;     ///< [s]
  double utm_step_us = 0;     ///< wall time of the UTM step (controllers + step) [us]
  double ground_step_us = 0;  ///< wall time of the ground step [us]
  double exchange_us = 0;     ///< wall time of reading vehicles and mirroring drones [us]
};

class DeliveryCosim {
 public:
  /// Called after Start() and after every Step() with the state and the shared time [s].
  using StepObserver = std::function<void(const World&, const SimState&, double time)>;

  /// `controllers` has one non-null controller per drone; `deliveries` name distinct Friend
  /// drones. Delivery drones start kScheduled. `seed` as in `utm run --seed` (episode 0).
  /// Throws std::invalid_argument on inconsistent arguments. `ground` must outlive this.
  DeliveryCosim(World world, std::vector<std::unique_ptr<policy::Controller>> controllers,
                std::vector<DeliverySpec> deliveries, GroundSim& ground, std::uint64_t seed);

  /// Checks the shared step length (|ground dt - world dt| <= 1e-9, else
  /// std::runtime_error), performs launches due at the current time, mirrors the drones and
  /// calls the observer. Call once before Step().
  void Start(StepObserver observer = {});
  /// One lockstep step: UTM step, ground step, then the times must agree (|diff| <= 1e-6 s,
  /// else std::runtime_error); then launches, landings, returns, recoveries and mirroring.
  void Step();

  const World& world() const { return world_; }
  const SimState& state() const { return state_; }
  /// Shared time [s].
  double time() const;
  const std::vector<DeliverySpec>& deliveries() const { return deliveries_; }
  DeliveryPhase phase(int delivery) const { return phases_[delivery]; }
  const std::vector<LaunchRecord>& launches() const { return launches_; }
  const std::vector<RecoveryRecord>& recoveries() const { return recoveries_; }
  const std::vector<LockstepRecord>& lockstep() const { return lockstep_; }

 private:
  void Exchange();
  void Launch(int k, const Vec3& from, const Vec3& to, DeliveryPhase phase);

  World world_;
  std::vector<std::unique_ptr<policy::Controller>> controllers_;
  std::vector<DeliverySpec> deliveries_;
  GroundSim& ground_;
  SimState state_;
  Rng controller_rng_;
  std::vector<int> actions_;
  std::vector<DeliveryPhase> phases_;
  std::vector<double> phase_since_;               ///< time the current phase began [s]
  std::vector<std::optional<Vec3>> vehicle_pos_;  ///< last known position per delivery
  double time0_ = 0;
  std::int64_t steps_ = 0;
  bool started_ = false;
  std::vector<LaunchRecord> launches_;
  std::vector<RecoveryRecord> recoveries_;
  std::vector<LockstepRecord> lockstep_;
  StepObserver observer_;
};

}  // namespace utm::cosim
