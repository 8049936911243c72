// The three-agent template as a single-agent environment for Python (utmsim.Env, docs/python.md):
// the Hero takes its actions from the caller, every other drone flies its scenario controller,
// and an episode is exactly the one `utm run` flies (policy::runEpisode's loop, the same seeds),
// so a caller that feeds the Hero's scenario policy back reproduces `utm run` bit for bit.
//
// Seeding (Gymnasium's reset(seed) semantics on `utm run`'s seeds): reset(seed) starts episode 0
// of base seed `seed`, reset() without one the next episode; episode k flies with
// deriveSeed(base, k), as episode k of `utm run --seed base --episodes N`. The first base seed
// is the constructor's, or the scenario's `seed`.
//
// Rewards: training/rewards.h for the file's phase (Phase 1 rewards for PHASE1/PHASE2 files,
// Phase 3 Scenario 1/2 for theirs), with the robust curriculum's constants (robustRewards) when
// the observation is the ego layout, as the trainers use them. Termination as training/utm_env:
// goal and collision terminate; the step limit terminates when the layout observes the time to
// go (ego) and truncates otherwise (paper).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "policy/controller.h"
#include "policy/episode_runner.h"
#include "policy/episode_stats.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/scenario.pb.h"
#include "training/rewards.h"
#include "utm/observation_layout.h"
#include "utm/rng.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::python {

/// Result of one HeroEnv::step.
struct HeroStep {
  double reward = 0.0;      ///< the Hero's reward for the step (training/rewards.h)
  bool terminated = false;  ///< goal, collision, or the step limit under the ego layout
  bool truncated = false;   ///< the step limit under the paper layout
};

class HeroEnv {
 public:
  /// Loads and builds three-agent scenario `path` (needs a HERO agent). `layout`: the Hero's
  /// observation; default the layout of the Hero's policy checkpoint, else the paper's.
  /// Throws scenario::ScenarioError (file:line:col) or std::runtime_error / invalid_argument.
  HeroEnv(const std::string& path, std::optional<std::uint64_t> seed,
          std::optional<ObservationLayout> layout);

  ObservationLayout layout() const { return layout_; }
  int obsDim() const { return heroObsDim(layout_); }
  /// The Hero features (names, units, bounds) of the layout for the scenario's World.
  std::vector<Feature> features() const;

  /// Starts the next episode (a new base seed when `seed` is given) and writes the Hero's first
  /// observation (obs.size() == obsDim()).
  void reset(std::optional<std::uint64_t> seed, std::span<float> obs);
  /// One step with the Hero's action in [0, 6); writes the next observation. Throws
  /// std::logic_error before reset() or after the episode ended, std::invalid_argument for an
  /// action outside [0, 6).
  HeroStep step(int action, std::span<float> obs);

  const World& world() const { return *episode_world_; }
  const SimState& state() const { return state_; }
  std::uint64_t baseSeed() const { return base_seed_; }
  std::uint64_t episodeSeed() const { return episode_seed_; }
  /// Episode index since the last seeding (0 after reset(seed)).
  int episode() const { return episode_; }
  bool running() const { return started_ && state_.outcome == EpisodeStatus::kRunning; }
  /// The current episode as runEpisode reports it.
  policy::EpisodeSummary episodeSummary() const;
  /// The episodes finished since the last seeding, as `utm run` aggregates them.
  const policy::EpisodeStats& stats() const { return stats_; }
  /// The scenario's World (the first episode's; generated encounters change per episode).
  const World& baseWorld() const { return world_; }

 private:
  void observe(std::span<float> obs) const;

  scenario::Scenario file_;
  World world_;
  std::vector<std::unique_ptr<policy::Controller>> controllers_;
  std::shared_ptr<const scenario::EncounterGenerator> encounters_;
  std::shared_ptr<const World> generated_;
  const World* episode_world_ = &world_;
  ObservationLayout layout_ = ObservationLayout::kPaper;
  training::Phase phase_ = training::Phase::kPhase1;
  training::RewardConfig rewards_;
  std::uint64_t base_seed_ = 0;
  std::uint64_t episode_seed_ = 0;
  int episode_ = -1;
  bool started_ = false;
  SimState state_;
  Rng controller_rng_{1};
  std::vector<int> actions_;
  policy::EpisodeStats stats_;
};

}  // namespace utm::python
