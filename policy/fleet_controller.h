// Fleet control for corridor runs: one action per flying drone per step.
//
// - Cooperative drones run the chosen avoidance mode:
//   * kHero: the Hero policy on the drone's own 36-D observation (utm::buildHeroObservation),
//     presented in the training template's frame (utm::toTemplateFrame).
//     Adversary slot = the most threatening intruder within camera range (see selectIntruder),
//     friend slot = the formation partner while it flies. All cooperative decisions of a step
//     are ONE batched forward pass (policy::Actor::greedyBatch).
//   * kMvp: Modified Voltage Potential resolution (policy/mvp_controller.h) at full strength:
//     cooperative drones fly velocity commands (utm::ActionMode::kVelocity; configureFleet()).
//   * kMvpMoves: the same resolution mapped onto the six discrete moves.
//   * kOrca: ORCA-3D (policy/orca_controller.h) on velocity commands, like kMvp.
//   * kNone: route follower without avoidance.
//   * kGuard: the route follower through the one-step collision guard (policy/collision_guard.h):
//     the rule-based floor of the guarded fleet policy, so a sweep shows what the learned part
//     adds to the guard.
//   * kFleet: the dense-traffic fleet policy (docs/fleet-policy.md): a set network
//     (policy/fleet_actor.h) on each drone's multi-intruder observation
//     (utm/intruder_observation.h: K most threatening neighbours by time to loss of separation),
//     one batched forward pass per step for all cooperative drones, the six moves, through the
//     one-step collision guard (policy/collision_guard.h): moves ending next to another drone
//     (the formation partner included) are masked and the policy's best remaining move flown.
//   * kHybrid: kFleet with an MVP shield: a drone whose most threatening intruder is in LoS or
//     will be within FleetShield::time_to_loss_s flies the six-move MVP's action instead,
//     through the same guard (the moves ranked by how close they are to MVP's).
// - Non-cooperative drones follow their route.
// - Interceptors (Role::kAdversary, chasing their own AgentSpec::target) fly the chosen
//   InterceptorMode:
//   * kPolicy: the trained Adversary policy (e.g. policy/adversary_phase2.ckpt) on the
//     interceptor's 18-D observation with its own target in the Hero slot
//     (utm::buildAdversaryObservation(world, state, self, target)); the action frame faces that
//     target (utm::referenceDirection), as the template's Adversary faces the Hero. All
//     interceptor decisions of a step are ONE batched forward pass (Actor::greedyBatch).
//   * kPursuit: scripted pursuit, the closest action to target position + velocity * lead
//     (Fleet::pursuit_lead_s). The library default (no policy needed); `utm regress` uses it so
//     that goldens never depend on retrained policies, `utm sweep` defaults to kPolicy.
//   Interceptors are decided the same way whatever the cooperative AvoidanceMode.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "policy/actor.h"
#include "policy/collision_guard.h"
#include "policy/fleet_actor.h"
#include "policy/mvp_controller.h"
#include "policy/orca_controller.h"
#include "utm/fleet_step.h"
#include "utm/intruder_observation.h"
#include "utm/spatial_grid.h"
#include "utm/template_frame.h"

namespace utm::policy {

/// Avoidance used by cooperative drones.
enum class AvoidanceMode : std::uint8_t {
  kHero,
  kMvp,
  kMvpMoves,
  kNone,
  kOrca,
  kFleet,
  kHybrid,
  kGuard
};

/// "hero", "mvp", "mvp-moves", "none", "orca", "fleet", "hybrid", "guard".
const char* avoidanceModeName(AvoidanceMode m);
/// Parses a name of avoidanceModeName; throws std::invalid_argument naming the value.
AvoidanceMode parseAvoidanceMode(const std::string& name);

/// How interceptors choose their actions (see the file comment).
enum class InterceptorMode : std::uint8_t {
  kPolicy,   ///< trained Adversary policy, one batched forward pass per step
  kPursuit,  ///< scripted pursuit of target position + velocity * Fleet::pursuit_lead_s
};

/// "policy", "pursuit".
const char* interceptorModeName(InterceptorMode m);
/// Parses a name of interceptorModeName; throws std::invalid_argument naming the value.
InterceptorMode parseInterceptorMode(const std::string& name);

/// Most threatening intruder of drone `self`: among flying drones j != self, j != partner
/// within camera_range [m] (3-D distance, true positions), the one with the smallest time to
/// collision (utm::evaluateEncounter with the observation's collision radius, TTC cap and risk
/// range), then the highest risk, then the smallest distance, then the lowest index. -1 when
/// none is in range. `grid` must index the flying drones (cell >= camera_range is not needed;
/// any cell size works, a cell of about camera_range is fastest).
int selectIntruder(const World& world, const SimState& state, const SpatialGrid& grid, int self,
                   int partner, std::vector<std::int32_t>& scratch);

/// True for the modes that fly the fleet policy (kFleet, kHybrid).
bool fleetPolicyMode(AvoidanceMode m);

/// When kHybrid hands a drone to the MVP shield.
struct FleetShield {
  double time_to_loss_s = 3.0;  ///< shield when the first intruder's time to LoS is below [s]
};

/// True for the modes whose cooperative drones fly velocity commands (kMvp, kOrca).
bool velocityCommanded(AvoidanceMode m);

/// The fleet as `mode` flies it: kMvp and kOrca command their cooperative drones by velocity
/// (utm::ActionMode::kVelocity), every other mode by the six moves; other drones unchanged.
Fleet configureFleet(const Fleet& fleet, AvoidanceMode mode);

/// Chooses every drone's action for one fleet step. One controller per run and thread.
class FleetController {
 public:
  /// `hero` is required (non-null) for kHero and must take kHeroObsDim inputs and give
  /// kNumActions outputs; `adversary` likewise for InterceptorMode::kPolicy with
  /// kAdversaryObsDim inputs (ignored for kPursuit); the cooperative drones' action modes must
  /// be those of configureFleet(fleet, mode); throws std::invalid_argument otherwise (and, for
  /// kOrca, as orcaParameters does).
  /// `fleet_policy` is required for kFleet and kHybrid (6 actions; its observation is
  /// utm::IntruderObservationParams with its K and the fleet's conflict zones).
  FleetController(const Fleet& fleet, AvoidanceMode mode, std::unique_ptr<Actor> hero = nullptr,
                  const MvpOptions& mvp = {},
                  InterceptorMode interceptors = InterceptorMode::kPursuit,
                  std::unique_ptr<Actor> adversary = nullptr, const OrcaOptions& orca = {},
                  std::unique_ptr<FleetActor> fleet_policy = nullptr,
                  const FleetShield& shield = {});

  /// Writes the commands of the flying drones of `sim` after sim.sense(): actions (size
  /// fleet.size()) for discrete drones, velocities [m/s] (size fleet.size(), needed only when
  /// some drone is velocity-commanded, i.e. kMvp or kOrca) for the others.
  void decide(const FleetSim& sim, std::span<int> actions, std::span<Vec3> velocities = {});

  /// Threads decide() may use for the fleet policy's observations and forward pass (kFleet,
  /// kHybrid; >= 1, default 1). Decisions are identical at any thread count (fixed chunks,
  /// utm::forEachChunk). Throws std::invalid_argument for < 1.
  void setThreads(int threads);
  int threads() const { return threads_; }

  AvoidanceMode mode() const { return mode_; }
  /// kHero: the observations of the last decide() (kHeroObsDim x count, one column per
  /// cooperative flying drone, in slot order) and their slots.
  Eigen::Ref<const Eigen::MatrixXf> lastObservations() const {
    return obs_.leftCols(static_cast<Eigen::Index>(coop_.size()));
  }
  std::span<const int> lastCooperative() const { return coop_; }
  /// kHero: adversary-slot intruder chosen for slot i at the last decide() (-1 none).
  int lastIntruder(int i) const { return intruder_[i]; }
  /// kFleet / kHybrid: the raw observations and masks of the last decide() (one column per
  /// cooperative flying drone, in slot order, as lastCooperative()).
  Eigen::Ref<const Eigen::MatrixXf> lastFleetObservations() const {
    return fleet_obs_.leftCols(static_cast<Eigen::Index>(coop_.size()));
  }
  Eigen::Ref<const Eigen::MatrixXf> lastFleetMasks() const {
    return fleet_mask_.leftCols(static_cast<Eigen::Index>(coop_.size()));
  }
  /// kHybrid: drones the shield flew at the last decide() (1 = MVP action), per slot.
  std::span<const std::uint8_t> lastShielded() const { return shielded_; }
  FleetActor* fleetPolicy() { return fleet_policy_.get(); }
  const FleetActor* fleetPolicy() const { return fleet_policy_.get(); }
  const IntruderObservationParams& fleetObservation() const { return fleet_params_; }
  /// The collision guard of kFleet, kHybrid and kGuard (policy/collision_guard.h).
  const CollisionGuard& guard() const { return guard_; }
  /// kFleet / kHybrid / kGuard: cooperative drones whose guarded move at the last decide() was
  /// not the argmax of their preference (the policy's, the shield's or the route follower's).
  std::int64_t lastGuardOverrides() const;
  Actor* hero() { return hero_.get(); }
  const Actor* hero() const { return hero_.get(); }

  InterceptorMode interceptorMode() const { return interceptor_mode_; }
  /// kPolicy: the interceptor observations of the last decide() (kAdversaryObsDim x count, one
  /// column per flying interceptor, in slot order) and their slots.
  Eigen::Ref<const Eigen::MatrixXf> lastInterceptorObservations() const {
    return adv_obs_.leftCols(static_cast<Eigen::Index>(interceptors_.size()));
  }
  std::span<const int> lastInterceptors() const { return interceptors_; }
  const Actor* adversary() const { return adversary_.get(); }

 private:
  /// kPolicy: batched Adversary decisions of the flying interceptors.
  void decideInterceptors(const SimState& s, std::span<int> actions);
  /// kFleet / kHybrid: batched fleet-policy decisions of the cooperative drones.
  void decideFleet(const FleetSim& sim, std::span<int> actions);
  /// kGuard: the route follower's move of every cooperative drone through the guard.
  void decideGuarded(const FleetSim& sim, std::span<int> actions);
  /// Every drone of coop_ flies guard_.act on its column of fleet_logits_ (into `actions`).
  void guardAll(const FleetSim& sim, std::span<int> actions);

  const Fleet& fleet_;
  AvoidanceMode mode_;
  std::unique_ptr<Actor> hero_;
  MvpController mvp_;
  std::optional<OrcaController> orca_;  // kOrca only
  SpatialGrid grid_;
  std::vector<std::uint8_t> coop_mask_;
  std::vector<int> coop_;
  std::vector<int> intruder_;
  std::vector<int> batch_actions_;
  std::vector<std::int32_t> scratch_;
  TemplateGeometry template_;
  Eigen::MatrixXf obs_;
  InterceptorMode interceptor_mode_;
  std::unique_ptr<Actor> adversary_;
  std::vector<int> interceptors_;  // kPolicy: flying interceptors of the last decide()
  std::vector<int> adv_actions_;
  Eigen::MatrixXf adv_obs_;
  std::unique_ptr<FleetActor> fleet_policy_;
  FleetShield shield_;
  CollisionGuard guard_;
  std::vector<std::vector<std::int32_t>> guard_scratch_;  // one per thread
  std::vector<std::int64_t> guard_overrides_;             // per thread, last decide()
  IntruderObservationParams fleet_params_;
  int threads_ = 1;
  std::vector<IntruderScratch> fleet_scratch_;             // one per thread
  Eigen::MatrixXf fleet_obs_, fleet_mask_, fleet_logits_;  // logits: kFleet/kHybrid/kGuard
  std::vector<std::uint8_t> shielded_;
  std::vector<int> shield_actions_;
};

}  // namespace utm::policy

namespace utm::policy {

/// Outcome of one fleet run.
struct FleetRunResult {
  RunMetrics metrics;     ///< SeparationMetrics::Summary() after finish()
  int steps = 0;          ///< fleet steps run
  int drones = 0;         ///< fleet slots (flights, partners, interceptors)
  int peak_airborne = 0;  ///< largest number of drones flying at once
  /// The cooperative flights' totals (the flights the avoidance controller flies):
  /// SeparationMetrics::GroupTotals of FlightKind::kCooperative after finish().
  FlightGroupTotals cooperative;
  /// Guarded modes (kFleet, kHybrid, kGuard): cooperative decisions taken, and those where the
  /// guard flew another move than the preferred one (FleetController::lastGuardOverrides).
  std::int64_t guarded_decisions = 0;
  std::int64_t guard_overrides = 0;
};

/// Called after every decide() with the sim and the controller (e.g. to sample decisions).
using FleetStepHook = std::function<void(const FleetSim&, const FleetController&)>;

/// Runs `fleet` to the end with cooperative drones in `mode` and interceptors in `interceptors`:
/// sense, decide, advance until done(), then finish(). `hero` (kHero only), `adversary`
/// (InterceptorMode::kPolicy only) and `fleet_policy` (kFleet, kHybrid) are copied, so one
/// prototype can serve many runs and threads. Same inputs -> identical result.
FleetRunResult runFleet(const Fleet& fleet, AvoidanceMode mode, const Actor* hero,
                        std::uint64_t seed, const FleetStepHook& hook = {},
                        DetectionMode detection = DetectionMode::kGrid,
                        InterceptorMode interceptors = InterceptorMode::kPursuit,
                        const Actor* adversary = nullptr, const FleetActor* fleet_policy = nullptr);

}  // namespace utm::policy
