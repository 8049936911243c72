// Evaluation of trained policies on the paper's four settings (Table I) and on generated
// encounters (files with `encounters`: episode k flies the encounter of its seed): the Hero
// (and the Friend, which flies the same Hero policy) and the Adversary are flown by
// checkpoints.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "policy/controller.h"
#include "policy/episode_stats.h"

namespace utm::training {

/// A non-learned Hero that can take the checkpoint's place in an evaluation.
enum class HeroStandIn {
  kPolicy,           ///< none: the Hero flies hero_checkpoint
  kReferenceEvader,  ///< the worst-case reference evader (policy/reference_evader.h), defaults
  kClairvoyant,      ///< the clairvoyant planner (policy/clairvoyant_planner.h), defaults, on
                     ///< hero_checkpoint as its base policy: it simulates the drones' real
                     ///< controllers
};

/// One evaluation setting.
struct EvalSpec {
  std::string scenario_file;         ///< stock scenario of the setting
  std::string hero_checkpoint;       ///< flies the Hero and the Friend
  std::string adversary_checkpoint;  ///< flies the Adversary ("" = scenario's own controller)
  int episodes = 200;                ///< >= 1
  std::uint64_t seed = 1;            ///< episode k uses deriveSeed(seed, k)
  bool greedy = true;                ///< argmax actions (false: sampled from pi)
  /// When set (and adversary_checkpoint is empty), the Adversary flies the scripted pursuit
  /// with this lead time [s] instead of the scenario's own controller.
  std::optional<double> pursuit_lead_s;
  /// Who flies the Hero (not the Friend): hero_checkpoint, or a yardstick row of a table.
  HeroStandIn hero_stand_in = HeroStandIn::kPolicy;
  /// When non-null, flies the Hero (not the Friend) instead of hero_checkpoint or a stand-in.
  /// Not owned; must outlive evaluate(). Lets a caller record decisions.
  policy::Controller* hero_controller = nullptr;
  /// Called with the episode index k (0-based) before episode k is flown.
  std::function<void(int)> on_episode;
};

/// Runs the episodes and aggregates them. Throws ScenarioError / std::runtime_error on bad
/// files.
policy::EpisodeStats evaluate(const EvalSpec& spec);

}  // namespace utm::training
