#include "training/clairvoyant_distillation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>

#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "policy/scripted_controllers.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "training/cross_entropy_fit.h"
#include "utm/observation_layout.h"
#include "utm/rng.h"

namespace utm::training {

namespace {

constexpr std::uint64_t kDistillStream = 0xd157'0000'0000'0001ull;

/// Flies the Hero on the student's greedy action and records, at every decision, the Hero's
/// observation and a label (see the header): the student's own action unless its future
/// collides within the blame window and a first action does better; then the student's
/// favourite among the first actions with the best outcome found.
class Labeller final : public policy::Controller {
 public:
  Labeller(int blame_window, policy::PolicyController& student, policy::ClairvoyantPlanner& teacher,
           std::vector<float>& obs, std::vector<int>& labels, std::vector<float>& targets,
           long& relabelled)
      : blame_window_(blame_window),
        student_(student),
        teacher_(teacher),
        obs_(obs),
        labels_(labels),
        targets_(targets),
        relabelled_(relabelled) {}
  int act(const World& w, const SimState& s, int self, Rng& rng) override {
    // The planner's base policy is the student: its base action is the student's own.
    const policy::ClairvoyantPlanner::Search search = teacher_.firstActionValues(w, s, self, rng);
    const int own = search.base_action;
    const std::array<double, kNumActions>& values = search.values;
    student_.observe(w, s, self, scratch_);
    const std::span<const float> lg = student_.actor().logits(scratch_);
    const std::vector<float> logits(lg.begin(), lg.end());
    int best_outcome = -1;
    for (const double v : values)
      best_outcome = std::max(best_outcome, policy::ClairvoyantPlanner::outcomeOf(v));
    int label = own;
    const int doom = policy::ClairvoyantPlanner::stepsToCollision(values[own]);
    if (doom >= 0 && doom <= blame_window_ && best_outcome > 0) {
      for (int a = 0; a < kNumActions; ++a) {
        if (policy::ClairvoyantPlanner::outcomeOf(values[a]) != best_outcome) continue;
        if (policy::ClairvoyantPlanner::outcomeOf(values[label]) != best_outcome ||
            logits[a] > logits[label]) {
          label = a;
        }
      }
    }
    obs_.insert(obs_.end(), scratch_.begin(), scratch_.end());
    labels_.push_back(label);
    // Target: the student's own distribution, or the label where it was relabelled.
    const float top = *std::max_element(logits.begin(), logits.end());
    float sum = 0;
    std::array<float, kNumActions> p{};
    for (int a = 0; a < kNumActions; ++a) sum += p[a] = std::exp(logits[a] - top);
    for (int a = 0; a < kNumActions; ++a) {
      targets_.push_back(label == own ? p[a] / sum : static_cast<float>(a == label));
    }
    relabelled_ += label != own;
    return own;
  }

 private:
  int blame_window_;
  policy::PolicyController& student_;
  policy::ClairvoyantPlanner& teacher_;
  std::vector<float> scratch_;
  std::vector<float>& obs_;
  std::vector<int>& labels_;
  std::vector<float>& targets_;
  long& relabelled_;
};

void checkSpec(const DistillSpec& spec, const policy::Checkpoint& hero) {
  if (spec.iterations < 1 || spec.episodes < 1 || spec.epochs < 1 || spec.minibatch < 1 ||
      !(spec.learning_rate > 0) || spec.pursuit_leads.size() + spec.adversaries.size() == 0) {
    throw std::invalid_argument(
        "distillation: iterations, episodes, epochs, minibatch, blame window >= 1, lr > 0 and "
        "at least one opponent");
  }
  if (hero.role != policy::PolicyRole::kHero || hero.policy.numParams() == 0 || hero.shield ||
      hero.predictive_shield) {
    throw std::invalid_argument("distillation: " + spec.hero_checkpoint +
                                " is not an unshielded Hero MLP checkpoint");
  }
  policy::checkClairvoyantParams(spec.teacher);
}

}  // namespace

DistillResult distillClairvoyant(
    const DistillSpec& spec,
    const std::function<void(int, const DistillIteration&)>& on_iteration) {
  const auto t0 = std::chrono::steady_clock::now();
  DistillResult result;
  result.checkpoint = policy::loadCheckpoint(spec.hero_checkpoint);
  policy::Checkpoint& hero = result.checkpoint;
  checkSpec(spec, hero);
  const scenario::Scenario s = scenario::loadScenario(spec.scenario_file);
  const World base = scenario::buildWorld(s, spec.scenario_file);
  std::unique_ptr<scenario::EncounterGenerator> encounters;
  if (s.has_encounters()) {
    encounters = std::make_unique<scenario::EncounterGenerator>(s, base, spec.scenario_file);
  }
  std::vector<policy::Checkpoint> adversaries;
  for (const std::string& path : spec.adversaries)
    adversaries.push_back(policy::loadCheckpoint(path));
  const auto opponents = static_cast<int>(spec.pursuit_leads.size() + adversaries.size());
  const int dim = heroObsDim(hero.layout);
  std::vector<float> obs;
  std::vector<int> labels;
  std::vector<float> targets;  // kNumActions per decision
  for (int it = 0; it < spec.iterations; ++it) {
    const auto ti = std::chrono::steady_clock::now();
    DistillIteration fig;
    const auto before = static_cast<long>(labels.size());
    policy::PolicyController student(hero, true);
    policy::PolicyController partner(hero, true);
    int goals = 0;
    int collisions = 0;
    for (int k = 0; k < spec.episodes; ++k) {
      const std::uint64_t seed =
          deriveSeed(spec.seed ^ kDistillStream, static_cast<std::uint64_t>(it) * 1'000'000ull + k);
      const std::shared_ptr<const World> world =
          encounters ? encounters->generate(seed) : std::make_shared<const World>(base);
      const int o = k % opponents;
      std::vector<std::unique_ptr<policy::Controller>> owned;
      std::vector<policy::Controller*> raw(static_cast<std::size_t>(world->size()), nullptr);
      for (int i = 0; i < world->size(); ++i) {
        if (i == world->hero) {
          raw[i] = &student;
        } else if (world->agents[i].role != Role::kAdversary) {
          raw[i] = &partner;
        } else if (o < static_cast<int>(spec.pursuit_leads.size())) {
          owned.push_back(std::make_unique<policy::PursuitInterceptor>(spec.pursuit_leads[o]));
          raw[i] = owned.back().get();
        } else {
          owned.push_back(std::make_unique<policy::PolicyController>(
              adversaries[o - spec.pursuit_leads.size()], true));
          raw[i] = owned.back().get();
        }
      }
      policy::ClairvoyantPlanner teacher(raw, spec.teacher);
      Labeller labeller(spec.blame_window_steps, student, teacher, obs, labels, targets,
                        fig.relabelled);
      if (world->hero >= 0) raw[world->hero] = &labeller;
      const EpisodeStatus outcome = policy::runEpisode(*world, raw, seed).outcome;
      goals += outcome == EpisodeStatus::kGoalReached;
      collisions += outcome == EpisodeStatus::kCollision;
    }
    fig.decisions = static_cast<long>(labels.size()) - before;
    fig.hero_goal_rate = static_cast<double>(goals) / spec.episodes;
    fig.hero_collision_rate = static_cast<double>(collisions) / spec.episodes;

    const auto n = static_cast<Eigen::Index>(labels.size());
    Eigen::MatrixXf x(dim, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      hero.normalizer.normalize({obs.data() + j * dim, static_cast<std::size_t>(dim)},
                                {x.col(j).data(), static_cast<std::size_t>(dim)});
    }
    CrossEntropyFit fit;
    fit.epochs = spec.epochs;
    fit.minibatch = spec.minibatch;
    fit.learning_rate = spec.learning_rate;
    fit.seed = deriveSeed(spec.seed, 100 + static_cast<std::uint64_t>(it));
    fig.accuracy_before = greedyAgreement(hero.policy, x, labels);
    fitCrossEntropy(hero.policy, x,
                    Eigen::Map<const Eigen::MatrixXf>(targets.data(), kNumActions, n), fit);
    fig.accuracy = greedyAgreement(hero.policy, x, labels);
    fig.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ti).count();
    result.iterations.push_back(fig);
    if (on_iteration) on_iteration(it, fig);
  }
  hero.resume.reset();
  hero.provenance.phase = "distill";
  hero.provenance.seed = spec.seed;
  hero.provenance.episodes_trained += static_cast<std::uint64_t>(spec.iterations) * spec.episodes;
  const DistillIteration& last = result.iterations.back();
  hero.provenance.final_metrics = {{"last_iteration_hero_goal_rate", last.hero_goal_rate},
                                   {"last_iteration_hero_collision_rate", last.hero_collision_rate},
                                   {"label_accuracy", last.accuracy}};
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace utm::training
