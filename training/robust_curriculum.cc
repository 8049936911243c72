#include "training/robust_curriculum.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "policy/checkpoint.h"

namespace utm::training {

namespace {

std::string roundPath(const RobustPlan& p, const char* who, int k) {
  return fmt::format("{}/robust/{}_r{}.ckpt", p.policy_dir, who, k);
}

std::string logPath(const RobustPlan& p, const char* who, int k) {
  return fmt::format("{}/robust/train_{}_r{}.csv", p.policy_dir, who, k);
}

std::string leads(const RobustPlan& p) {
  std::string out;
  for (const double l : p.pursuit_leads)
    out += fmt::format("{}pursuit({:g} s)", out.empty() ? "" : ", ", l);
  return out;
}

// ", 25 % of the episodes on scenario1, scenario2" (empty without paper encounters).
// "scenario1, scenario2".
std::string stems(const std::vector<std::string>& files) {
  std::string out;
  for (const std::string& f : files) {
    out += (out.empty() ? "" : ", ") + std::filesystem::path(f).stem().string();
  }
  return out;
}

std::string paperNote(const RobustPlan& p, const std::vector<std::string>& files) {
  if (p.paper_fraction <= 0.0 || files.empty()) return "";
  return fmt::format(", {:g} % of the episodes on {}", 100 * p.paper_fraction, stems(files));
}

std::string cloneRoundLine(const RobustPlan& p) {
  return fmt::format("round 0a: hero cloned from the reference evader, {} teacher episodes vs {}",
                     p.clone_episodes, leads(p));
}

std::string exploiterPath(const RobustPlan& p, int round, int k) {
  return fmt::format("{}/robust/exploiter_h{}_{}.ckpt", p.policy_dir, round, k);
}

std::string exploiterHeroPath(const RobustPlan& p, int round) {
  return fmt::format("{}/robust/hero_h{}.ckpt", p.policy_dir, round);
}

std::string heroRoundName(const RobustPlan& p, int exploiter_round) {
  return exploiter_round == 0 ? fmt::format("hero_r{}", p.rounds)
                              : fmt::format("hero_h{}", exploiter_round);
}

// An Adversary phase (Phase 2 rules) learning against the frozen `hero`.
PhaseSpec adversaryRound(std::string scenario_file, std::uint64_t episodes, std::string output,
                         std::string log, ObservationLayout layout, std::string hero,
                         std::uint64_t seed_salt) {
  PhaseSpec adv;
  adv.phase = Phase::kPhase2;
  adv.scenario_file = std::move(scenario_file);
  adv.episodes = episodes;
  adv.learning_rate = 3e-4;
  adv.output = std::move(output);
  adv.log_csv = std::move(log);
  adv.layout = layout;
  adv.hero_checkpoint = std::move(hero);
  adv.seed_salt = seed_salt;
  return adv;
}

// A Hero round fine-tuned from `init` on generated encounters against the scripted pursuers and
// the trained `population`.
PhaseSpec heroRound(const RobustPlan& p, std::uint64_t episodes, std::string output,
                    std::string log, std::string init, std::vector<std::string> population) {
  PhaseSpec hero;
  hero.phase = Phase::kScenario2;
  hero.scenario_file = p.scenario_file;
  hero.episodes = episodes;
  hero.learning_rate = 1e-4;
  hero.output = std::move(output);
  hero.log_csv = std::move(log);
  hero.init_checkpoint = std::move(init);
  hero.pursuit_leads = p.pursuit_leads;
  hero.adversary_population = std::move(population);
  hero.entropy_coef = p.entropy_coef;
  hero.rewards = robustRewards();
  return hero;
}

// The exploiter rounds H1..Hn (see the header) after the adversarial rounds.
void appendExploiterRounds(const RobustPlan& plan, const std::vector<std::string>& population,
                           std::vector<std::string>& history, std::vector<PhaseSpec>& out) {
  if (plan.exploiter_rounds < 0 || plan.exploiters_per_round < 1 ||
      !(plan.exploiter_fraction > 0.0 && plan.exploiter_fraction <= 1.0)) {
    throw std::invalid_argument(
        "exploiter rounds need exploiter_rounds >= 0, exploiters_per_round >= 1 and "
        "exploiter_fraction in (0, 1]");
  }
  std::vector<std::string> exploiters;
  for (int j = 1; j <= plan.exploiter_rounds; ++j) {
    const std::string hero_before = out.back().output;
    for (int k = 1; k <= plan.exploiters_per_round; ++k) {
      PhaseSpec ex =
          adversaryRound(plan.exploiter_file, plan.exploiter_episodes, exploiterPath(plan, j, k),
                         fmt::format("{}/robust/train_exploiter_h{}_{}.csv", plan.policy_dir, j, k),
                         ObservationLayout::kEgo, hero_before,
                         1000 * static_cast<std::uint64_t>(j) + static_cast<std::uint64_t>(k));
      history.push_back(fmt::format("round H{}: exploiter {} fresh vs frozen {} on {}, {} episodes",
                                    j, k, heroRoundName(plan, j - 1),
                                    std::filesystem::path(plan.exploiter_file).stem().string(),
                                    plan.exploiter_episodes));
      ex.rounds = history;
      out.push_back(ex);
      exploiters.push_back(ex.output);
    }
    PhaseSpec hero = heroRound(plan, plan.exploiter_hero_episodes, exploiterHeroPath(plan, j),
                               fmt::format("{}/robust/train_hero_h{}.csv", plan.policy_dir, j),
                               hero_before, population);
    hero.mixed_scenarios = plan.hero_paper_files;
    hero.mixed_fraction = plan.exploiter_fraction;
    hero.mixed_population = exploiters;
    if (!plan.paper_adversary.empty()) hero.mixed_population.push_back(plan.paper_adversary);
    hero.mixed_pursuit_leads = {0.0};
    history.push_back(fmt::format(
        "round H{}: hero from {}, {} episodes, {:g} % on {} vs exploiters h1..h{}{} and "
        "pursuit(0 s), the rest generated vs the population",
        j, heroRoundName(plan, j - 1), plan.exploiter_hero_episodes, 100 * plan.exploiter_fraction,
        stems(plan.hero_paper_files), j,
        plan.paper_adversary.empty() ? "" : ", the paper's adversary"));
    hero.rounds = history;
    out.push_back(hero);
  }
}

}  // namespace

std::vector<PhaseSpec> robustCurriculum(const RobustPlan& plan) {
  if (plan.rounds < 1) throw std::invalid_argument("the robust curriculum needs rounds >= 1");
  std::vector<PhaseSpec> out;
  std::vector<std::string> history;
  PhaseSpec hero0;
  hero0.phase = Phase::kScenario2;
  hero0.scenario_file = plan.scenario_file;
  hero0.episodes = plan.hero_episodes0;
  hero0.learning_rate = 3e-4;
  hero0.output = roundPath(plan, "hero", 0);
  hero0.log_csv = logPath(plan, "hero", 0);
  hero0.layout = ObservationLayout::kEgo;
  hero0.pursuit_leads = plan.pursuit_leads;
  if (plan.clone_episodes > 0) {
    hero0.init_checkpoint = robustClonePath(plan);
    hero0.learning_rate = 1e-4;
    history.push_back(cloneRoundLine(plan));
  }
  hero0.entropy_coef = plan.entropy_coef;
  hero0.rewards = robustRewards();
  history.push_back(fmt::format("round 0: hero from {}, {} episodes vs {}{}",
                                plan.clone_episodes > 0 ? "the clone" : "scratch",
                                plan.hero_episodes0, leads(plan),
                                paperNote(plan, plan.hero_paper_files)));
  hero0.mixed_scenarios = plan.hero_paper_files;
  hero0.mixed_fraction = plan.paper_fraction;
  hero0.rounds = history;
  out.push_back(hero0);
  std::vector<std::string> population;
  // Each round's Adversaries: name, observation layout, PPO seed salt.
  struct Kind {
    const char* name;
    ObservationLayout layout;
    std::uint64_t seed_salt;
  };
  std::vector<Kind> kinds = {{"adversary", ObservationLayout::kEgo, 0}};
  if (plan.paper_layout_adversaries)
    kinds.push_back({"adversary_paper", ObservationLayout::kPaper, 1});
  std::string names;
  for (int k = 1; k <= plan.rounds; ++k) {
    for (const Kind& kd : kinds) {
      const char* kind = kd.name;
      PhaseSpec adv = adversaryRound(plan.scenario_file, plan.adversary_episodes,
                                     roundPath(plan, kind, k), logPath(plan, kind, k), kd.layout,
                                     roundPath(plan, "hero", k - 1), kd.seed_salt);
      adv.entropy_coef = plan.entropy_coef;
      if (k > 1) adv.init_checkpoint = roundPath(plan, kind, k - 1);
      history.push_back(fmt::format("round {}: {} {} vs frozen hero_r{}, {} episodes{}", k, kind,
                                    k > 1 ? fmt::format("from {}_r{}", kind, k - 1) : "fresh",
                                    k - 1, plan.adversary_episodes,
                                    paperNote(plan, plan.adversary_paper_files)));
      adv.mixed_scenarios = plan.adversary_paper_files;
      adv.mixed_fraction = plan.paper_fraction;
      adv.rounds = history;
      out.push_back(adv);
      population.push_back(adv.output);
      names += fmt::format(", {}_r{}", kind, k);
    }

    PhaseSpec hero =
        heroRound(plan, plan.hero_episodes, roundPath(plan, "hero", k), logPath(plan, "hero", k),
                  roundPath(plan, "hero", k - 1), population);
    history.push_back(fmt::format("round {}: hero from hero_r{}, {} episodes vs {}{}{}", k, k - 1,
                                  plan.hero_episodes, leads(plan), names,
                                  paperNote(plan, plan.hero_paper_files)));
    hero.mixed_scenarios = plan.hero_paper_files;
    hero.mixed_fraction = plan.paper_fraction;
    hero.rounds = history;
    out.push_back(hero);
  }
  appendExploiterRounds(plan, population, history, out);
  return out;
}

std::string robustClonePath(const RobustPlan& plan) {
  return plan.policy_dir + "/robust/hero_clone.ckpt";
}

CloneResult cloneRound0(const RobustPlan& plan, std::uint64_t seed, const std::string& command_line,
                        const std::string& git_commit) {
  CloneSpec clone;
  clone.scenario_file = plan.scenario_file;
  clone.pursuit_leads = plan.pursuit_leads;
  clone.episodes = plan.clone_episodes;
  clone.seed = seed;
  CloneResult r = cloneReferenceEvader(clone);
  r.checkpoint.provenance.command_line = command_line;
  r.checkpoint.provenance.git_commit = git_commit;
  r.checkpoint.provenance.rounds = {cloneRoundLine(plan)};
  const std::string path = robustClonePath(plan);
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  policy::saveCheckpoint(path, r.checkpoint);
  return r;
}

std::string robustHeroPath(const RobustPlan& plan) { return plan.policy_dir + "/hero_robust.ckpt"; }

std::string robustAdversaryPath(const RobustPlan& plan) {
  return plan.policy_dir + "/adversary_robust.ckpt";
}

namespace {

std::string undistilledHero(const RobustPlan& plan) {
  return plan.exploiter_rounds > 0 ? exploiterHeroPath(plan, plan.exploiter_rounds)
                                   : roundPath(plan, "hero", plan.rounds);
}

}  // namespace

std::string lastRoundHero(const RobustPlan& plan) {
  return plan.distill_iterations > 0 ? robustDistilledPath(plan) : undistilledHero(plan);
}

std::vector<std::string> robustRoundAdversaries(const RobustPlan& plan) {
  std::vector<std::string> out;
  for (int k = 1; k <= plan.rounds; ++k) {
    out.push_back(roundPath(plan, "adversary", k));
    if (plan.paper_layout_adversaries) out.push_back(roundPath(plan, "adversary_paper", k));
  }
  return out;
}

std::string robustDistilledPath(const RobustPlan& plan) {
  return plan.policy_dir + "/robust/hero_distilled.ckpt";
}

DistillResult distillRound(const RobustPlan& plan, std::uint64_t seed,
                           const std::string& command_line, const std::string& git_commit,
                           const std::function<void(int, const DistillIteration&)>& on_iteration) {
  DistillSpec spec;
  spec.scenario_file = plan.scenario_file;
  spec.hero_checkpoint = undistilledHero(plan);
  spec.pursuit_leads = plan.pursuit_leads;
  spec.adversaries = robustRoundAdversaries(plan);
  spec.iterations = plan.distill_iterations;
  spec.episodes = plan.distill_episodes;
  spec.blame_window_steps = plan.distill_blame_window;
  spec.seed = seed;
  DistillResult r = distillClairvoyant(spec, on_iteration);
  policy::Provenance& prov = r.checkpoint.provenance;
  prov.command_line = command_line;
  prov.git_commit = git_commit;
  prov.rounds.push_back(fmt::format(
      "round D: {} from {}, {} expert iterations x {} episodes, clairvoyant planner (depth {}, "
      "{}-step macros, blame window {} steps) labelling vs {} and {} trained adversaries",
      std::filesystem::path(robustDistilledPath(plan)).stem().string(),
      std::filesystem::path(spec.hero_checkpoint).stem().string(), spec.iterations, spec.episodes,
      spec.teacher.depth, spec.teacher.macro_steps, spec.blame_window_steps, leads(plan),
      spec.adversaries.size()));
  policy::saveCheckpoint(robustDistilledPath(plan), r.checkpoint);
  return r;
}

std::string lastRoundAdversary(const RobustPlan& plan) {
  return roundPath(plan, "adversary", plan.rounds);
}

}  // namespace utm::training
