// Behaviour cloning of a teacher controller into a policy network (the robust curriculum's
// kick-start): the teacher (the reference evader, policy/reference_evader.h) flies the Hero on
// generated encounters against an opponent population; every decision is recorded as (the
// Hero's observation in the student's layout, the teacher's action); the student's policy MLP
// is then fitted by minibatch cross-entropy (Adam), its observation normaliser by the recorded
// observations. The value network is left at its initialisation for PPO to learn.
//
// Deterministic: episode k uses deriveSeed(seed, k); minibatches are shuffled by a generator
// seeded from `seed`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "utm/observation_layout.h"

namespace utm::training {

struct CloneSpec {
  std::string scenario_file;                            ///< a generated-encounter file
  std::vector<double> pursuit_leads = {0.0, 0.5, 1.0};  ///< opponents, one per episode [s]
  int episodes = 2000;                                  ///< teacher episodes, >= 1
  int epochs = 10;                       ///< passes over the recorded decisions, >= 1
  int minibatch = 256;                   ///< decisions per gradient step, >= 1
  double learning_rate = 1e-3;           ///< Adam step size, > 0
  std::vector<int> hidden = {256, 128};  ///< student's hidden widths
  ObservationLayout layout = ObservationLayout::kEgo;
  std::uint64_t seed = 1;
};

struct CloneResult {
  policy::Checkpoint checkpoint;  ///< role Hero, policy fitted, value untrained, features set
  long decisions = 0;             ///< recorded (observation, action) pairs
  double teacher_goal_rate = 0;   ///< of the recorded episodes
  double accuracy = 0;            ///< student's greedy agreement with the teacher after fitting
  double seconds = 0;
};

/// Records the teacher and fits the student. Throws ScenarioError / std::invalid_argument.
CloneResult cloneReferenceEvader(const CloneSpec& spec);

}  // namespace utm::training
