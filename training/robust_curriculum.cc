#include "training/robust_curriculum.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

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
std::string paperNote(const RobustPlan& p, const std::vector<std::string>& files) {
  if (p.paper_fraction <= 0.0 || files.empty()) return "";
  std::string stems;
  for (const std::string& f : files) {
    stems += (stems.empty() ? "" : ", ") + std::filesystem::path(f).stem().string();
  }
  return fmt::format(", {:g} % of the episodes on {}", 100 * p.paper_fraction, stems);
}

std::string cloneRoundLine(const RobustPlan& p) {
  return fmt::format("round 0a: hero cloned from the reference evader, {} teacher episodes vs {}",
                     p.clone_episodes, leads(p));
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
  for (int k = 1; k <= plan.rounds; ++k) {
    PhaseSpec adv;
    adv.phase = Phase::kPhase2;
    adv.scenario_file = plan.scenario_file;
    adv.episodes = plan.adversary_episodes;
    adv.learning_rate = 3e-4;
    adv.output = roundPath(plan, "adversary", k);
    adv.log_csv = logPath(plan, "adversary", k);
    adv.layout = ObservationLayout::kEgo;
    adv.hero_checkpoint = roundPath(plan, "hero", k - 1);
    adv.entropy_coef = plan.entropy_coef;
    if (k > 1) adv.init_checkpoint = roundPath(plan, "adversary", k - 1);
    history.push_back(fmt::format("round {}: adversary {} vs frozen hero_r{}, {} episodes{}", k,
                                  k > 1 ? fmt::format("from adversary_r{}", k - 1) : "fresh", k - 1,
                                  plan.adversary_episodes,
                                  paperNote(plan, plan.adversary_paper_files)));
    adv.mixed_scenarios = plan.adversary_paper_files;
    adv.mixed_fraction = plan.paper_fraction;
    adv.rounds = history;
    out.push_back(adv);
    population.push_back(adv.output);

    PhaseSpec hero;
    hero.phase = Phase::kScenario2;
    hero.scenario_file = plan.scenario_file;
    hero.episodes = plan.hero_episodes;
    hero.learning_rate = 1e-4;
    hero.output = roundPath(plan, "hero", k);
    hero.log_csv = logPath(plan, "hero", k);
    hero.init_checkpoint = roundPath(plan, "hero", k - 1);
    hero.pursuit_leads = plan.pursuit_leads;
    hero.adversary_population = population;
    hero.entropy_coef = plan.entropy_coef;
    hero.rewards = robustRewards();
    std::string names;
    for (int j = 1; j <= k; ++j) names += fmt::format(", adversary_r{}", j);
    history.push_back(fmt::format("round {}: hero from hero_r{}, {} episodes vs {}{}{}", k, k - 1,
                                  plan.hero_episodes, leads(plan), names,
                                  paperNote(plan, plan.hero_paper_files)));
    hero.mixed_scenarios = plan.hero_paper_files;
    hero.mixed_fraction = plan.paper_fraction;
    hero.rounds = history;
    out.push_back(hero);
  }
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

}  // namespace utm::training
