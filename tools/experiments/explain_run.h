// Explanation driver (`utm explain`): flies evaluation episodes of a trained Phase 3 Hero on its
// stock scenario, records every Hero decision, and runs the xai/ pipeline (the paper's ten
// methods, Table III and the sanity checks) on them.
//
// Episodes: Hero and Friend fly the Hero checkpoint <policy_dir>/paper/hero_scenario<N>.ckpt (the
// paper's Phase 3 Hero), the Adversary <policy_dir>/adversary_phase2.ckpt, all greedy; episode k
// uses deriveSeed(seed, k). The first four episodes are kept as 3-D trajectories. The KL baseline
// is <policy_dir>/hero_phase1.ckpt; the randomisation check uses the cascade plus four fully
// randomised copies of the Hero net; Fig. 1 reads <policy_dir>/train_scenario<N>.csv when it
// exists.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "xai/explainer.h"

namespace utm::experiments {

struct ExplainRunConfig {
  int scenario = 1;        ///< Phase 3 scenario: 1 or 2
  int episodes = 200;      ///< evaluation episodes, >= 5 (five consistency splits)
  std::uint64_t seed = 1;  ///< seed of the episodes and of the XAI sampling
  bool log_pi = false;     ///< saliency target log pi(a|s) instead of the chosen logit
  std::string scenario_dir = "scenarios/stock";  ///< folder of scenario1/2.pbtxt
  std::string policy_dir = "policy";             ///< folder of the checkpoints and training logs
};

/// Runs the episodes and the pipeline. `on_episode` is called with the number of episodes
/// flown (1..episodes) after each. Throws std::invalid_argument for a config outside the
/// ranges above or invalid pipeline input, scenario::ScenarioError for a bad scenario file and
/// std::runtime_error for a missing or unreadable checkpoint.
xai::ExplainReport runExplain(const ExplainRunConfig& config,
                              const std::function<void(int)>& on_episode = {});

}  // namespace utm::experiments
