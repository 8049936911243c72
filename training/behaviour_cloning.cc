#include "training/behaviour_cloning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "policy/episode_runner.h"
#include "policy/reference_evader.h"
#include "policy/scripted_controllers.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "training/cross_entropy_fit.h"
#include "utm/actions.h"
#include "utm/rng.h"

namespace utm::training {

namespace {

constexpr std::uint64_t kCloneStream = 0xc10e'0000'0000'0001ull;

/// The teacher, recording the Hero's observation and action at every decision.
class Recorder final : public policy::Controller {
 public:
  Recorder(ObservationLayout layout, std::vector<float>& obs, std::vector<int>& actions)
      : layout_(layout), obs_(obs), actions_(actions) {}
  int act(const World& w, const SimState& s, int self, Rng& rng) override {
    const int a = teacher_.act(w, s, self, rng);
    const auto at = obs_.size();
    obs_.resize(at + static_cast<std::size_t>(heroObsDim(layout_)));
    buildHeroObservation(layout_, w, s, self, w.adversary, w.friend_,
                         {obs_.data() + at, static_cast<std::size_t>(heroObsDim(layout_))});
    actions_.push_back(a);
    return a;
  }

 private:
  ObservationLayout layout_;
  policy::ReferenceEvader teacher_;
  std::vector<float>& obs_;
  std::vector<int>& actions_;
};

}  // namespace

CloneResult cloneReferenceEvader(const CloneSpec& spec) {
  if (spec.episodes < 1 || spec.epochs < 1 || spec.minibatch < 1 || !(spec.learning_rate > 0) ||
      spec.pursuit_leads.empty()) {
    throw std::invalid_argument(
        "behaviour cloning: episodes, epochs, minibatch >= 1, lr > 0 and "
        "at least one pursuit lead");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const scenario::Scenario s = scenario::loadScenario(spec.scenario_file);
  const World base = scenario::buildWorld(s, spec.scenario_file);
  std::unique_ptr<scenario::EncounterGenerator> encounters;
  if (s.has_encounters()) {
    encounters = std::make_unique<scenario::EncounterGenerator>(s, base, spec.scenario_file);
  }
  const int dim = heroObsDim(spec.layout);
  std::vector<float> obs;
  std::vector<int> labels;
  CloneResult result;
  int goals = 0;
  for (int k = 0; k < spec.episodes; ++k) {
    const std::uint64_t seed = deriveSeed(spec.seed ^ kCloneStream, static_cast<std::uint64_t>(k));
    const std::shared_ptr<const World> world =
        encounters ? encounters->generate(seed) : std::make_shared<const World>(base);
    std::vector<std::unique_ptr<policy::Controller>> owned;
    for (int i = 0; i < world->size(); ++i) {
      if (i == world->hero) {
        owned.push_back(std::make_unique<Recorder>(spec.layout, obs, labels));
      } else if (world->agents[i].role == Role::kAdversary) {
        const double lead =
            spec.pursuit_leads[static_cast<std::size_t>(k) % spec.pursuit_leads.size()];
        owned.push_back(std::make_unique<policy::PursuitInterceptor>(lead));
      } else {
        owned.push_back(std::make_unique<policy::ReferenceEvader>());
      }
    }
    std::vector<policy::Controller*> raw;
    for (auto& c : owned) raw.push_back(c.get());
    goals += policy::runEpisode(*world, raw, seed).outcome == EpisodeStatus::kGoalReached;
  }
  const auto n = static_cast<Eigen::Index>(labels.size());
  result.decisions = n;
  result.teacher_goal_rate = static_cast<double>(goals) / spec.episodes;

  policy::Normalizer normalizer(dim);
  for (Eigen::Index j = 0; j < n; ++j) {
    normalizer.update({obs.data() + j * dim, static_cast<std::size_t>(dim)});
  }
  normalizer.freeze();
  Eigen::MatrixXf x(dim, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    normalizer.normalize({obs.data() + j * dim, static_cast<std::size_t>(dim)},
                         {x.col(j).data(), static_cast<std::size_t>(dim)});
  }

  std::vector<int> sizes{dim};
  sizes.insert(sizes.end(), spec.hidden.begin(), spec.hidden.end());
  std::vector<int> value_sizes = sizes;
  sizes.push_back(kNumActions);
  value_sizes.push_back(1);
  policy::Mlp<float> student =
      policy::Mlp<float>::orthogonal(sizes, std::sqrt(2.0), 0.01, deriveSeed(spec.seed, 1));
  policy::Mlp<float> value =
      policy::Mlp<float>::orthogonal(value_sizes, std::sqrt(2.0), 1.0, deriveSeed(spec.seed, 2));
  CrossEntropyFit fit;
  fit.epochs = spec.epochs;
  fit.minibatch = spec.minibatch;
  fit.learning_rate = spec.learning_rate;
  fit.seed = deriveSeed(spec.seed, 3);
  fitCrossEntropy(student, x, oneHot(labels, kNumActions), fit);
  result.accuracy = greedyAgreement(student, x, labels);

  policy::Checkpoint& ck = result.checkpoint;
  ck.role = policy::PolicyRole::kHero;
  ck.layout = spec.layout;
  ck.policy = std::move(student);
  ck.value = std::move(value);
  ck.normalizer = std::move(normalizer);
  for (const Feature& f : heroFeatures(base, spec.layout)) {
    ck.features.push_back({f.name, f.group, f.unit, f.lo, f.hi});
  }
  ck.provenance.phase = "clone";
  ck.provenance.seed = spec.seed;
  ck.provenance.episodes_trained = static_cast<std::uint64_t>(spec.episodes);
  ck.provenance.final_metrics = {{"teacher_goal_rate", result.teacher_goal_rate},
                                 {"clone_accuracy", result.accuracy},
                                 {"decisions", static_cast<double>(n)}};
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace utm::training
