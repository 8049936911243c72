#include "tools/python/hero_env.h"

#include <stdexcept>

#include "policy/checkpoint.h"
#include "policy/controller_factory.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/actions.h"
#include "utm/step.h"

namespace utm::python {

namespace {

training::Phase heroPhase(scenario::Phase phase) {
  switch (phase) {
    case scenario::SCENARIO1_SINGLE_ATTACK:
      return training::Phase::kScenario1;
    case scenario::SCENARIO2_PERSISTENT:
      return training::Phase::kScenario2;
    default:
      return training::Phase::kPhase1;
  }
}

/// The layout of the Hero's scenario policy, if it flies one.
std::optional<ObservationLayout> heroPolicyLayout(const scenario::Scenario& file, const World& w) {
  const scenario::Controller& c = file.agent(w.hero).controller();
  if (!c.has_policy()) return std::nullopt;
  return policy::loadCheckpoint(c.policy().checkpoint()).layout;
}

}  // namespace

HeroEnv::HeroEnv(const std::string& path, std::optional<std::uint64_t> seed,
                 std::optional<ObservationLayout> layout) {
  file_ = scenario::loadScenario(path);
  world_ = scenario::buildWorld(file_, path);
  if (world_.hero < 0) throw std::invalid_argument(path + ": the scenario has no HERO agent");
  controllers_ = policy::makeControllers(file_, world_);
  if (file_.has_encounters()) {
    encounters_ = std::make_shared<const scenario::EncounterGenerator>(file_, world_, path);
  }
  layout_ = layout.value_or(heroPolicyLayout(file_, world_).value_or(ObservationLayout::kPaper));
  phase_ = heroPhase(file_.phase());
  if (layout_ == ObservationLayout::kEgo) rewards_ = training::robustRewards();
  rewards_.time_observed = layout_ == ObservationLayout::kEgo;
  base_seed_ = seed.value_or(world_.seed);
}

std::vector<Feature> HeroEnv::features() const { return heroFeatures(world_, layout_); }

void HeroEnv::observe(std::span<float> obs) const {
  const World& w = *episode_world_;
  buildHeroObservation(layout_, w, state_, w.hero, w.adversary, w.friend_, obs);
}

void HeroEnv::reset(std::optional<std::uint64_t> seed, std::span<float> obs) {
  if (seed) {
    base_seed_ = *seed;
    episode_ = -1;
    stats_ = {};
  }
  ++episode_;
  episode_seed_ = deriveSeed(base_seed_, static_cast<std::uint64_t>(episode_));
  generated_ = encounters_ ? encounters_->generate(episode_seed_) : nullptr;
  episode_world_ = generated_ ? generated_.get() : &world_;
  state_ = resetState(*episode_world_, episode_seed_);
  controller_rng_ = Rng(policy::controllerSeed(episode_seed_));
  actions_.assign(episode_world_->size(), 0);
  started_ = true;
  observe(obs);
}

HeroStep HeroEnv::step(int action, std::span<float> obs) {
  if (!running()) {
    throw std::logic_error(started_ ? "step() after the episode ended; call reset()"
                                    : "step() before reset()");
  }
  if (action < 0 || action >= kNumActions) {
    throw std::invalid_argument("action " + std::to_string(action) + " is outside [0, 6)");
  }
  const World& w = *episode_world_;
  const training::RewardMemo before = training::rewardMemo(w, state_);
  // runEpisode's loop, with the Hero's decision taken from the caller.
  for (int i = 0; i < w.size(); ++i) {
    if (!state_.flying(i)) {
      actions_[i] = 0;
    } else {
      actions_[i] = i == w.hero ? action : controllers_[i]->act(w, state_, i, controller_rng_);
    }
  }
  utm::step(w, state_, actions_);
  HeroStep r;
  r.reward = training::stepReward(phase_, rewards_, w, before, state_);
  const bool timeout = state_.outcome == EpisodeStatus::kTimeout;
  r.terminated = state_.outcome == EpisodeStatus::kGoalReached ||
                 state_.outcome == EpisodeStatus::kCollision || (timeout && rewards_.time_observed);
  r.truncated = timeout && !rewards_.time_observed;
  if (state_.outcome != EpisodeStatus::kRunning) stats_.add(episodeSummary());
  observe(obs);
  return r;
}

policy::EpisodeSummary HeroEnv::episodeSummary() const {
  return policy::summarizeEpisode(*episode_world_, state_);
}

}  // namespace utm::python
