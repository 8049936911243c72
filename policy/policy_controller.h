// A trained policy (checkpoint) flying one drone: builds the drone's observation in the
// checkpoint's layout (paper: 36-D Hero/Friend, 18-D Adversary; ego: utm/ego_observation.h),
// normalises it and picks the greedy or sampled action, through the checkpoint's evasion shield
// or its predictive shield when it has one (policy/evasion_shield.h, policy/predictive_shield.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/actor.h"
#include "policy/checkpoint.h"
#include "policy/controller.h"

namespace utm::policy {

class PolicyController final : public Controller {
 public:
  /// Takes the loaded checkpoint; `greedy` = argmax action, else sampled from pi.
  /// Throws std::invalid_argument when the checkpoint's input size does not match the
  /// observation of its role in its layout or it has not 6 actions.
  PolicyController(const Checkpoint& checkpoint, bool greedy);

  /// Hero/Friend drones use the Hero observation (intruder = World::adversary, partner = the
  /// other of Hero/Friend); adversaries use the Adversary observation with target World::hero.
  int act(const World& world, const SimState& state, int self, Rng& rng) override;

  /// Fills `obs` for drone `self` as act() does.
  void observe(const World& world, const SimState& state, int self, std::vector<float>& obs) const;

  Actor& actor() { return actor_; }

 private:
  Actor actor_;
  PolicyRole role_;
  ObservationLayout layout_;
  bool greedy_;
  std::optional<EvasionShieldParams> shield_;
  /// With a predictive shield: the unshielded greedy network its futures fly, and the shield.
  std::unique_ptr<PolicyController> base_;
  std::unique_ptr<PredictiveShield> predictive_;
  std::vector<float> obs_;
};

}  // namespace utm::policy
