// The robust curriculum (`utm train --robust`): a Hero that must avoid any attacker rather than
// remember one trajectory. Every phase trains on generated encounters (scenarios/
// encounter_generator.h) with the ego-centric observation (utm/ego_observation.h):
//
//   round 0a  the reference evader cloned into the Hero's network (training/behaviour_cloning.h);
//   round 0   Hero (PPO from the clone) against scripted pursuers (lead times 0, 0.5, 1 s);
//   round k   (k = 1..rounds) an Adversary, initialised from the previous round's (fresh in
//             round 1), trains against the frozen Hero of round k-1 to find its holes; then
//             the Hero of round k-1 is fine-tuned against the population of every Adversary so
//             far plus the scripted pursuers (fictitious play: each episode draws one opponent).
//
//   round D   (distill_iterations > 0, last) expert iterations: the clairvoyant planner labels
//             the last Hero's decisions and the Hero is fitted to them
//             (training/clairvoyant_distillation.h).
//
//   round Hj  (j = 1..exploiter_rounds, after the adversarial rounds) exploiter rounds, the
//             league's "exploiters": `exploiters_per_round` fresh Adversaries train from scratch
//             against the frozen current Hero on the paper's own encounter (Phase 2), the way
//             `utm exploit` measures a Hero; then the Hero is fine-tuned on generated encounters
//             against the population and, in `exploiter_fraction` of its episodes, on the
//             paper's Scenario 1 and 2 encounters against every exploiter so far, the paper's
//             Phase 2 Adversary and scripted pursuit.
//
// Optionally, a fraction of every phase's episodes (RobustPlan::paper_fraction) flies the paper's
// own fixed encounters instead of generated ones.
//
// Checkpoints go to <policy_dir>/robust/{hero,adversary}_r<k>.ckpt; the final Hero is copied to
// <policy_dir>/hero_robust.ckpt and the last Adversary to <policy_dir>/adversary_robust.ckpt.
// Each Hero checkpoint lists the rounds before it in Provenance::rounds.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "training/behaviour_cloning.h"
#include "training/clairvoyant_distillation.h"
#include "training/curriculum.h"

namespace utm::training {

/// What the robust curriculum trains.
struct RobustPlan {
  std::string scenario_file = "scenarios/stock/robust.pbtxt";  ///< a file with `encounters`
  std::string policy_dir = "policy";
  int rounds = 3;                           ///< adversarial rounds after round 0, >= 1
  std::uint64_t hero_episodes0 = 20000;     ///< round 0 Hero episodes (PPO from the clone)
  std::uint64_t adversary_episodes = 4000;  ///< per round
  std::uint64_t hero_episodes = 8000;       ///< per round
  std::vector<double> pursuit_leads = {0.0, 0.5, 1.0};  ///< scripted pursuers [s]
  /// Round 0 starts from the reference evader cloned over this many teacher episodes
  /// (training/behaviour_cloning.h) instead of from scratch; 0 = from scratch.
  int clone_episodes = 2000;
  /// PPO entropy bonus of every phase: 0.01 (CleanRL's), not the paper's 0.05, which kept the
  /// round-0 Hero 5-10 points lower in a side-by-side run (docs/robust.md).
  double entropy_coef = 0.01;
  /// The paper's own fixed encounters, flown in `paper_fraction` of every phase's episodes
  /// (PhaseSpec::mixed_scenarios): the Hero's phases mix Scenario 1 and Scenario 2, the
  /// Adversary's Phase 2, so that adversaries also hunt for holes in the paper's geometry.
  /// Off by default: with 0.25 the Hero became more exploitable, not less (docs/robust.md).
  std::vector<std::string> hero_paper_files = {"scenarios/stock/scenario1.pbtxt",
                                               "scenarios/stock/scenario2.pbtxt"};
  std::vector<std::string> adversary_paper_files = {"scenarios/stock/phase2.pbtxt"};
  double paper_fraction = 0.0;  ///< in [0, 1]; 0 = generated encounters only
  /// Each adversarial round also trains an Adversary that observes the paper's 18-D layout
  /// (absolute positions; robust/adversary_paper_r<k>.ckpt), which the Hero's population then
  /// includes: `utm exploit --adversary-layout paper` trains that kind. On by default: it made
  /// the Hero less exploitable by both kinds (docs/robust.md).
  bool paper_layout_adversaries = true;
  /// Exploiter rounds after the adversarial rounds (0 = none). Off by default: three rounds made
  /// the final Hero more exploitable by fresh adversaries, not less (docs/robust.md).
  int exploiter_rounds = 0;
  int exploiters_per_round = 2;                  ///< fresh Adversaries per exploiter round, >= 1
  std::uint64_t exploiter_episodes = 4000;       ///< per exploiter (utm exploit's default)
  std::uint64_t exploiter_hero_episodes = 8000;  ///< Hero episodes per exploiter round
  /// Where exploiters learn: the paper's Phase 2 encounter, like `utm exploit`.
  std::string exploiter_file = "scenarios/stock/phase2.pbtxt";
  /// Share of the Hero's exploiter-round episodes flown on hero_paper_files against the
  /// exploiters (the rest: generated encounters against the population), in (0, 1].
  double exploiter_fraction = 0.5;
  /// The paper's Phase 2 Adversary, also flown in those episodes ("" = none).
  std::string paper_adversary;
  /// Expert iterations after the last round (training/clairvoyant_distillation.h): the
  /// clairvoyant planner labels the last Hero's decisions against the scripted pursuers and every
  /// round's Adversaries, and the Hero is fitted to the labels; 0 = none.
  int distill_iterations = 0;
  int distill_episodes = 1200;  ///< Hero episodes per expert iteration, >= 1
  /// DistillSpec::blame_window_steps of the expert iterations, >= 1.
  int distill_blame_window = DistillSpec{}.blame_window_steps;
};

/// The phases of `plan` in training order (their rounds provenance filled in as they will be
/// when trained in this order).
std::vector<PhaseSpec> robustCurriculum(const RobustPlan& plan);

/// Path of the cloned round-0 start (clone_episodes > 0).
std::string robustClonePath(const RobustPlan& plan);

/// Round 0a: clones the reference evader over plan.clone_episodes teacher episodes (seed
/// `seed`) and saves the student to robustClonePath(plan) with `command_line` / `git_commit` in
/// its provenance. Run it before the phases of robustCurriculum(plan) when clone_episodes > 0.
CloneResult cloneRound0(const RobustPlan& plan, std::uint64_t seed, const std::string& command_line,
                        const std::string& git_commit);

/// The trained opponents of rounds 1..rounds of `plan` (both kinds when
/// paper_layout_adversaries), in training order.
std::vector<std::string> robustRoundAdversaries(const RobustPlan& plan);

/// Path of the distilled Hero (distill_iterations > 0).
std::string robustDistilledPath(const RobustPlan& plan);

/// The expert iterations: distils lastRoundHero(plan) against the scripted pursuers and
/// robustRoundAdversaries(plan) (seed `seed`) and saves it to robustDistilledPath(plan), its
/// provenance the last Hero's rounds plus one line. Run after the phases of
/// robustCurriculum(plan) when distill_iterations > 0.
DistillResult distillRound(const RobustPlan& plan, std::uint64_t seed,
                           const std::string& command_line, const std::string& git_commit,
                           const std::function<void(int, const DistillIteration&)>& on_iteration);

/// Path of the final Hero / Adversary of `plan` (where `utm train --robust` copies them).
std::string robustHeroPath(const RobustPlan& plan);
std::string robustAdversaryPath(const RobustPlan& plan);

/// Checkpoints of the last Hero (the distilled one when distill_iterations > 0) and of the last
/// adversarial round's Adversary of `plan` (what robustHeroPath / robustAdversaryPath receive).
std::string lastRoundHero(const RobustPlan& plan);
std::string lastRoundAdversary(const RobustPlan& plan);

}  // namespace utm::training
