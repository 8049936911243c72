// The production TraCI backend: the UTM simulator (a World, its SimState and one controller per
// drone) seen through utm::traci::Backend, so `utm serve` can hand it to the TraCI server.
//
// With no client interference the backend runs exactly the episode `utm run` runs for the same
// scenario and seed (same reset seed, same controller stream, same step order), so TraCI
// positions match `utm run --fcd-output` step by step.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "policy/controller.h"
#include "tools/interop/traci/backend.h"
#include "utm/rng.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::traci {

/// Backend over one episode of the UTM simulator.
///
/// Vehicles: every drone that is flying (AgentStatus::kFlying) is a TraCI vehicle with id
/// AgentSpec::id, vehicle class custom1, type id = role name (hero, friend, adversary) and route
/// id "<id>_route". Drones flying at reset are in the simulation from time 0 and are reported as
/// loaded and departed by the first Step(). A drone that lands, crashes or is deactivated is
/// reported as arrived by the step that changed it. When the episode ends (goal, collision,
/// timeout) every drone still flying arrives with that step; time keeps advancing afterwards
/// with an empty simulation, and MinExpectedNumber() is then 0.
///
/// External control: a drone handed to the client (SetExternalControl) is not moved by its
/// controller; it holds its pose between MoveToXY calls and its speed is the distance it was
/// moved over the last step / dt. SetSpeed(v >= 0) also takes it from its controller and moves
/// it v * dt per step along its heading (not into an obstacle or out of the airspace: it then
/// stops); SetSpeed(< 0) ends that (the drone stays external if SetExternalControl made it so). The
/// simulator's step ignores it (it is taken out of the air for the step); afterwards the Hero's
/// collision and separation checks against externally controlled drones are done here with the same
/// radius, so an external intruder still counts.
class SimBackend final : public Backend {
 public:
  /// Called after reset (time 0, before the first Step) and after every Step with the state and
  /// the backend time [s]; used for FCD output.
  using StepObserver = std::function<void(const World&, const SimState&, double time)>;

  /// Takes the compiled `world` and one controller per drone (controllers.size() ==
  /// world.size(), none null; throws std::invalid_argument otherwise). `seed` is the base seed
  /// as given to `utm run --seed` (episode 0 of that run is reproduced).
  SimBackend(World world, std::vector<std::unique_ptr<policy::Controller>> controllers,
             std::uint64_t seed);

  /// Installs `observer` and calls it once for the current state.
  void SetStepObserver(StepObserver observer);

  const World& world() const { return world_; }
  const SimState& state() const { return state_; }
  /// Index of drone `id` in the World, or -1.
  int IndexOf(std::string_view id) const;

  // Backend
  double Time() const override;
  double DeltaT() const override;
  void Step() override;
  std::vector<std::string> VehicleIds() const override;
  std::optional<VehicleState> Vehicle(std::string_view id) const override;
  std::vector<std::string> LoadedIds() const override { return loaded_; }
  std::vector<std::string> DepartedIds() const override { return departed_; }
  std::vector<std::string> ArrivedIds() const override { return arrived_; }
  int MinExpectedNumber() const override;
  bool MoveToXY(std::string_view id, double x, double y, std::optional<double> z,
                std::optional<double> angle, std::string* error) override;
  bool SetExternalControl(std::string_view id, bool external, std::string* error) override;
  bool IsExternallyControlled(std::string_view id) const override;
  bool SetSpeed(std::string_view id, double speed, std::string* error) override;

 private:
  bool InSimulation(int i) const;
  /// Drone i is out of its controller's hands (external or speed-controlled).
  bool Held(int i) const { return external_[i] || set_speed_[i] >= 0.0; }
  void CheckExternalCollisions();

  World world_;
  std::vector<std::unique_ptr<policy::Controller>> controllers_;
  SimState state_;
  Rng controller_rng_;
  std::vector<int> actions_;
  std::vector<std::uint8_t> external_;
  std::vector<double> set_speed_;      ///< SetSpeed [m/s]; < 0 when not speed-controlled
  std::vector<std::uint8_t> present_;  ///< drone counted as a TraCI vehicle after the last step
  std::vector<Vec3> last_pos_;         ///< positions after the last step (external speed)
  std::map<std::string, int, std::less<>> index_;
  std::int64_t steps_ = 0;
  bool first_step_ = true;
  std::vector<std::string> loaded_, departed_, arrived_;
  StepObserver observer_;
};

}  // namespace utm::traci
