// Expert iteration for the Hero: the clairvoyant planner (policy/clairvoyant_planner.h), with
// the current Hero as its base policy, labels the decisions of the Hero on generated encounters
// against an opponent population; the Hero's policy network is then fitted to those labels
// (DAgger: the Hero flies, the planner labels every state it visits, the data of every
// iteration is kept). The label is the Hero's own action unless the Hero's own future collides
// within `blame_window_steps` and the planner finds a first move with a better outcome against
// that opponent; then it is the move the Hero itself prefers (highest logit) among those. So the
// fit teaches the Hero to leave the trajectories that lose shortly, where the decision is to
// blame, and keeps the rest.
//
// The planner knows the opponent; the Hero sees only its observation, so where the right move
// depends on which opponent it meets the fit can only average (docs/robust.md).
//
// Deterministic: episode k of iteration i uses deriveSeed(seed ^ stream, i * 1e6 + k) and
// opponent k mod |opponents|; minibatches are shuffled by a generator seeded from `seed`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/clairvoyant_planner.h"

namespace utm::training {

struct DistillSpec {
  std::string scenario_file;                            ///< a generated-encounter file
  std::string hero_checkpoint;                          ///< the start (Hero MLP, no shield)
  std::vector<double> pursuit_leads = {0.0, 0.5, 1.0};  ///< scripted opponents [s]
  std::vector<std::string> adversaries;                 ///< trained opponents (checkpoints)
  int iterations = 2;                                   ///< label-and-fit rounds, >= 1
  int episodes = 1200;                                  ///< Hero episodes per iteration, >= 1
  int epochs = 15;                    ///< passes over all data so far per iteration, >= 1
  int minibatch = 256;                ///< decisions per gradient step, >= 1
  double learning_rate = 1e-4;        ///< Adam step size, > 0
  policy::ClairvoyantParams teacher;  ///< the labelling planner's search
  /// A decision is relabelled only when the student's own future collides within this many
  /// steps (a loss further ahead is blamed on a later decision), >= 1.
  int blame_window_steps = 25;
  std::uint64_t seed = 1;
};

/// Figures of one iteration.
struct DistillIteration {
  double hero_goal_rate = 0;  ///< of the Hero's own episodes (greedy) this iteration
  double hero_collision_rate = 0;
  long decisions = 0;          ///< labelled this iteration
  long relabelled = 0;         ///< of which the planner's action differs from the Hero's
  double accuracy_before = 0;  ///< greedy agreement with all labels so far before the fit
  double accuracy = 0;         ///< and after it
  double seconds = 0;
};

struct DistillResult {
  policy::Checkpoint checkpoint;  ///< the fitted Hero (value network and normaliser kept)
  std::vector<DistillIteration> iterations;
  double seconds = 0;
};

/// Runs the iterations. `on_iteration(i, figures)` after each. Throws ScenarioError /
/// std::invalid_argument (bad spec, a shielded or non-Hero checkpoint).
DistillResult distillClairvoyant(
    const DistillSpec& spec,
    const std::function<void(int, const DistillIteration&)>& on_iteration = {});

}  // namespace utm::training
