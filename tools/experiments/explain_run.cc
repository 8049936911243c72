#include "tools/experiments/explain_run.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tools/experiments/decision_recorder.h"
#include "utm/actions.h"
#include "utm/rng.h"
#include "xai/mlp_policy_model.h"

namespace utm::experiments {

xai::ExplainReport runExplain(const ExplainRunConfig& config,
                              const std::function<void(int)>& on_episode) {
  if (config.scenario != 1 && config.scenario != 2) {
    throw std::invalid_argument(fmt::format("explain: scenario {} (1 or 2)", config.scenario));
  }
  if (config.episodes < 5) {
    throw std::invalid_argument(fmt::format("explain: {} episodes (>= 5)", config.episodes));
  }
  const std::string name = fmt::format("scenario{}", config.scenario);
  const std::string file = fmt::format("{}/{}.pbtxt", config.scenario_dir, name);
  const scenario::Scenario s = scenario::loadScenario(file);
  const World world = scenario::buildWorld(s, file);
  const policy::Checkpoint hero_ck =
      policy::loadCheckpoint(fmt::format("{}/paper/hero_{}.ckpt", config.policy_dir, name));
  const policy::Checkpoint baseline_ck =
      policy::loadCheckpoint(config.policy_dir + "/hero_phase1.ckpt");
  const policy::Checkpoint adversary_ck =
      policy::loadCheckpoint(config.policy_dir + "/adversary_phase2.ckpt");

  // 1. Evaluation episodes: Hero recorded, Friend flies the same policy, trained Adversary.
  std::vector<xai::Decision> decisions;
  std::vector<xai::TrajectoryPoint> trajectory;
  std::map<std::string, int> outcomes;
  auto recorder = std::make_unique<DecisionRecorder>(hero_ck, true, decisions);
  std::vector<std::unique_ptr<policy::Controller>> owned;
  std::vector<policy::Controller*> controllers;
  for (int i = 0; i < world.size(); ++i) {
    if (i == world.hero) {
      controllers.push_back(recorder.get());
      continue;
    }
    const bool adv = world.agents[i].role == Role::kAdversary;
    owned.push_back(std::make_unique<policy::PolicyController>(adv ? adversary_ck : hero_ck, true));
    controllers.push_back(owned.back().get());
  }
  constexpr int kTrajectoryEpisodes = 4;
  for (int k = 0; k < config.episodes; ++k) {
    recorder->setEpisode(k);
    policy::StepCallback on_step;
    if (k < kTrajectoryEpisodes) {
      on_step = [&](const SimState& st) {
        const char* labels[] = {"Hero", "Friend", "Adversary"};
        for (int i = 0; i < world.size(); ++i) {
          if (!st.flying(i) && st.step > 0) continue;
          trajectory.push_back({k, st.step, labels[static_cast<int>(world.agents[i].role)],
                                st.pos[i].x(), st.pos[i].y(), st.pos[i].z()});
        }
      };
    }
    const policy::EpisodeSummary e = policy::runEpisode(
        world, controllers, deriveSeed(config.seed, static_cast<std::uint64_t>(k)), on_step);
    ++outcomes[episodeStatusName(e.outcome)];
    if (on_episode) on_episode(k + 1);
  }

  // 2. The ten methods, Table III and the sanity checks.
  xai::MlpPolicyModel hero(hero_ck);
  xai::MlpPolicyModel baseline(baseline_ck);
  // The cascade (its last stage is one full draw) plus four more fully randomised networks.
  auto randomised = xai::cascadingRandomisation(hero, config.seed);
  for (auto& r : xai::fullRandomisations(hero, config.seed, 4)) randomised.push_back(std::move(r));
  xai::ExplainInput in;
  in.policy = &hero;
  in.policy_name = fmt::format("hero_{}", name);
  in.scenario = config.scenario;
  in.baseline = &baseline;
  for (auto& r : randomised) in.randomised.push_back({r.name, &r.model, r.full});
  in.features = xai::checkpointFeatures(hero_ck);
  for (int a = 0; a < kNumActions; ++a) {
    std::string n(actionName(static_cast<Action>(a)));
    std::replace(n.begin(), n.end(), '-', '_');
    in.action_names.push_back(n);
  }
  in.decisions = std::move(decisions);
  in.trajectory = std::move(trajectory);
  in.outcomes = outcomes;
  const std::string log = fmt::format("{}/train_{}.csv", config.policy_dir, name);
  if (std::filesystem::exists(log)) in.training_log = xai::readTrainingLogCsv(log);

  xai::ExplainOptions opt;
  opt.seed = config.seed;
  if (config.log_pi) opt.target = xai::AttributionTarget::kLogProb;
  return xai::explain(in, opt);
}

}  // namespace utm::experiments
