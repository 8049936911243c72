#include "policy/episode_runner.h"

#include <vector>

#include "utm/step.h"

namespace utm::policy {

EpisodeSummary runEpisode(const World& world, std::span<Controller* const> controllers,
                          std::uint64_t seed, const StepCallback& on_step) {
  SimState state = resetState(world, seed);
  Rng controller_rng(controllerSeed(seed));
  std::vector<int> actions(world.size(), 0);
  if (on_step) on_step(state);
  while (state.outcome == EpisodeStatus::kRunning) {
    for (int i = 0; i < world.size(); ++i) {
      actions[i] = state.flying(i) ? controllers[i]->act(world, state, i, controller_rng) : 0;
    }
    step(world, state, actions);
    if (on_step) on_step(state);
  }
  return summarizeEpisode(world, state);
}

std::uint64_t controllerSeed(std::uint64_t seed) { return deriveSeed(seed, 0xC0); }

EpisodeSummary summarizeEpisode(const World& world, const SimState& state) {
  EpisodeSummary out;
  out.outcome = state.outcome;
  out.collision = state.collision;
  out.steps = state.step;
  out.min_sep_adversary = state.min_sep_adversary;
  out.min_sep_friend = state.min_sep_friend;
  for (int i = 0; i < world.size(); ++i) {
    out.geofence_hits += state.geofence_hits[i];
    out.passes += state.passes[i];
  }
  if (world.hero >= 0) {
    out.hero_geofence_hits = state.geofence_hits[world.hero];
    out.hero_flown = state.flown[world.hero];
  }
  out.engaged = state.engaged;
  return out;
}

}  // namespace utm::policy
