#include "training/behaviour_cloning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "policy/episode_runner.h"
#include "policy/reference_evader.h"
#include "policy/scripted_controllers.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "training/adam.h"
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
  Adam adam(student.numParams());
  std::vector<float> grad(student.numParams());
  policy::Mlp<float>::BatchCache cache;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) order[j] = j;
  std::mt19937_64 gen(deriveSeed(spec.seed, 3));
  const auto mb = static_cast<Eigen::Index>(spec.minibatch);
  Eigen::MatrixXf batch, dlogits;
  for (int epoch = 0; epoch < spec.epochs; ++epoch) {
    for (Eigen::Index i = n - 1; i > 0; --i) {
      std::swap(order[i], order[gen() % static_cast<std::uint64_t>(i + 1)]);
    }
    for (Eigen::Index start = 0; start < n; start += mb) {
      const Eigen::Index b = std::min(mb, n - start);
      batch.resize(dim, b);
      for (Eigen::Index j = 0; j < b; ++j) batch.col(j) = x.col(order[start + j]);
      const Eigen::MatrixXf& logits = student.forwardBatch(batch, cache);
      dlogits.resize(kNumActions, b);
      for (Eigen::Index j = 0; j < b; ++j) {
        const Eigen::VectorXf z = logits.col(j).array() - logits.col(j).maxCoeff();
        const Eigen::VectorXf p = z.array().exp() / z.array().exp().sum();
        dlogits.col(j) = p / static_cast<float>(b);
        dlogits(labels[order[start + j]], j) -= 1.0f / static_cast<float>(b);
      }
      std::fill(grad.begin(), grad.end(), 0.0f);
      student.backward(cache, dlogits, grad);
      adam.step(student.params(), grad, static_cast<float>(spec.learning_rate));
    }
  }
  long agree = 0;
  for (Eigen::Index start = 0; start < n; start += 4096) {
    const Eigen::Index b = std::min<Eigen::Index>(4096, n - start);
    const Eigen::MatrixXf& logits = student.forwardBatch(x.middleCols(start, b), cache);
    for (Eigen::Index j = 0; j < b; ++j) {
      Eigen::Index best = 0;
      logits.col(j).maxCoeff(&best);
      agree += best == labels[start + j];
    }
  }
  result.accuracy = n > 0 ? static_cast<double>(agree) / n : 0.0;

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
