#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/controller_factory.h"
#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "scenarios/loader.h"
#include "scenarios/scenario_error.h"
#include "scenarios/world_builder.h"
#include "tools/commands.h"
#include "tools/progress.h"
#include "utm/actions.h"
#include "utm/rng.h"
#include "xai/explainer.h"
#include "xai/mlp_policy_model.h"
#include "xai/report_writer.h"

namespace utm::tools {

namespace {

struct ExplainCliOptions {
  int scenario = 0;
  int episodes = 200;
  std::uint64_t seed = 1;
  std::string out;
  bool json = false;
  bool log_pi = false;
  bool no_plots = false;
  std::string scenario_dir = "scenarios/stock";
  std::string policy_dir = "policy";
};

/// Flies the Hero with its policy and records every decision (observation as the policy saw it,
/// action, true adversary distance).
class RecordingController final : public policy::Controller {
 public:
  RecordingController(const policy::Checkpoint& ck, std::vector<xai::Decision>& out)
      : inner_(ck, true), out_(out) {}
  void setEpisode(int e) { episode_ = e; }
  int act(const World& world, const SimState& state, int self, Rng& rng) override {
    xai::Decision d;
    d.episode = episode_;
    d.step = state.step;
    inner_.observe(world, state, self, d.obs);
    d.action = inner_.act(world, state, self, rng);
    const int a = world.adversary;
    if (a >= 0 && state.flying(a)) d.adversary_distance = (state.pos[a] - state.pos[self]).norm();
    out_.push_back(std::move(d));
    return out_.back().action;
  }

 private:
  policy::PolicyController inner_;
  std::vector<xai::Decision>& out_;
  int episode_ = 0;
};

int runExplain(const ExplainCliOptions& o) {
  if (o.scenario != 1 && o.scenario != 2) {
    std::cerr << "utm explain: --scenario must be 1 or 2\n";
    return kExitBadInput;
  }
  if (o.episodes < 5) {
    std::cerr << "utm explain: --episodes must be >= 5 (five consistency splits)\n";
    return kExitBadInput;
  }
  const std::string name = fmt::format("scenario{}", o.scenario);
  const std::string file = fmt::format("{}/{}.pbtxt", o.scenario_dir, name);
  scenario::Scenario s;
  World world;
  policy::Checkpoint hero_ck, baseline_ck, adversary_ck;
  try {
    s = scenario::loadScenario(file);
    world = scenario::buildWorld(s, file);
    hero_ck = policy::loadCheckpoint(fmt::format("{}/hero_{}.ckpt", o.policy_dir, name));
    baseline_ck = policy::loadCheckpoint(o.policy_dir + "/hero_phase1.ckpt");
    adversary_ck = policy::loadCheckpoint(o.policy_dir + "/adversary_phase2.ckpt");
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "utm explain: " << e.what() << "\n";
    return kExitFailure;
  }

  // 1. Evaluation episodes: Hero recorded, Friend flies the same policy, trained Adversary.
  std::vector<xai::Decision> decisions;
  std::vector<xai::TrajectoryPoint> trajectory;
  std::map<std::string, int> outcomes;
  auto recorder = std::make_unique<RecordingController>(hero_ck, decisions);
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
  ProgressBar bar(o.episodes, "explain: episodes");
  constexpr int kTrajectoryEpisodes = 4;
  for (int k = 0; k < o.episodes; ++k) {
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
        world, controllers, deriveSeed(o.seed, static_cast<std::uint64_t>(k)), on_step);
    ++outcomes[episodeStatusName(e.outcome)];
    bar.update(k + 1);
  }

  // 2. The ten methods, Table III and the sanity checks.
  xai::MlpPolicyModel hero(hero_ck);
  xai::MlpPolicyModel baseline(baseline_ck);
  // The cascade (its last stage is one full draw) plus four more fully randomised networks.
  auto randomised = xai::cascadingRandomisation(hero, o.seed);
  for (auto& r : xai::fullRandomisations(hero, o.seed, 4)) randomised.push_back(std::move(r));
  xai::ExplainInput in;
  in.policy = &hero;
  in.policy_name = fmt::format("hero_{}", name);
  in.scenario = o.scenario;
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
  const std::string log = fmt::format("{}/train_{}.csv", o.policy_dir, name);
  if (std::filesystem::exists(log)) in.training_log = xai::readTrainingLogCsv(log);

  xai::ExplainOptions opt;
  opt.seed = o.seed;
  if (o.log_pi) opt.target = xai::AttributionTarget::kLogProb;
  const xai::ExplainReport rep = xai::explain(in, opt);
  try {
    std::filesystem::create_directories(o.out);
    const std::string script = o.no_plots ? "" : std::string(UTM_SOURCE_DIR) + "/tools/plot_xai.py";
    const int plot_status = xai::writeReport(rep, o.out, script);
    if (plot_status != 0) {
      std::cerr << "utm explain: the plot script failed (status " << plot_status << "), see "
                << o.out << "/plot_xai.log\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "utm explain: " << e.what() << "\n";
    return kExitFailure;
  }
  if (o.json) {
    std::cout << xai::summaryJson(rep).dump(2) << "\n";
  } else {
    std::cout << xai::tableThreeText({&rep});
    std::cout << "report: " << o.out << "/report.html\n";
  }
  return kExitOk;
}

}  // namespace

void addExplainCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ExplainCliOptions>();
  auto* cmd = app.add_subcommand(
      "explain",
      "Explain a Phase 3 Hero policy: the paper's ten XAI methods, Table III, sanity checks, "
      "figures and report.html");
  cmd->add_option("--scenario", o->scenario, "Phase 3 scenario: 1 or 2")->required();
  cmd->add_option("--episodes", o->episodes, "Evaluation episodes")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the episodes and of the XAI sampling")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (JSON, CSV, PNG, report.html)")->required();
  cmd->add_flag("--json", o->json, "Print the summary metrics as JSON on stdout");
  cmd->add_flag("--log-pi", o->log_pi,
                "Saliency target log pi(a|s) instead of the chosen action's logit");
  cmd->add_flag("--no-plots", o->no_plots, "Skip the matplotlib figures");
  cmd->add_option("--scenario-dir", o->scenario_dir, "Folder of the stock scenarios")
      ->capture_default_str();
  cmd->add_option("--policy-dir", o->policy_dir, "Folder of the trained checkpoints and logs")
      ->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = runExplain(*o); });
}

}  // namespace utm::tools
