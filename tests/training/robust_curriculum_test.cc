// A small version of `utm train --robust`: round 0, one adversarial round and one exploiter round
// at a few episodes each, on the stock generated-encounter file.
#include "training/robust_curriculum.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "policy/checkpoint.h"
#include "utm/ego_observation.h"

namespace utm::training {
namespace {

namespace fs = std::filesystem;

TEST(RobustCurriculumTest, PhasesChainTheRoundsAndRecordThem) {
  RobustPlan plan;
  plan.policy_dir = "p";
  plan.rounds = 3;
  plan.paper_fraction = 0.25;
  plan.paper_layout_adversaries = false;
  plan.exploiter_rounds = 0;
  const auto specs = robustCurriculum(plan);
  ASSERT_EQ(specs.size(), 7u);
  EXPECT_EQ(specs[0].output, "p/robust/hero_r0.ckpt");
  EXPECT_EQ(specs[0].init_checkpoint, "p/robust/hero_clone.ckpt");
  EXPECT_EQ(specs[5].phase, Phase::kPhase2);
  EXPECT_EQ(specs[5].init_checkpoint, "p/robust/adversary_r2.ckpt");
  EXPECT_EQ(specs[5].hero_checkpoint, "p/robust/hero_r2.ckpt");
  EXPECT_EQ(specs[6].adversary_population.size(), 3u);
  EXPECT_EQ(specs[6].pursuit_leads.size(), 3u);
  EXPECT_EQ(specs[6].rounds.size(), 8u);  // 0a clone, 0, then two per round
  // A quarter of every phase's episodes flies the paper's own encounters.
  EXPECT_EQ(specs[0].mixed_scenarios.size(), 2u);
  EXPECT_EQ(specs[1].mixed_scenarios, plan.adversary_paper_files);
  EXPECT_EQ(specs[6].mixed_scenarios, plan.hero_paper_files);
  EXPECT_DOUBLE_EQ(specs[6].mixed_fraction, 0.25);
  EXPECT_NE(specs[6].rounds[1].find("25 % of the episodes on scenario1, scenario2"),
            std::string::npos);
  EXPECT_NE(specs[6].rounds[2].find("on phase2"), std::string::npos);
  plan.clone_episodes = 0;
  EXPECT_TRUE(robustCurriculum(plan)[0].init_checkpoint.empty());
}

TEST(RobustCurriculumTest, PaperLayoutAdversariesJoinEveryRound) {
  RobustPlan plan;
  plan.policy_dir = "p";
  plan.rounds = 2;
  plan.paper_layout_adversaries = true;
  const auto specs = robustCurriculum(plan);
  ASSERT_EQ(specs.size(), 7u);  // r0, then (ego adversary, paper adversary, hero) per round
  EXPECT_EQ(specs[1].layout, ObservationLayout::kEgo);
  EXPECT_EQ(specs[2].layout, ObservationLayout::kPaper);
  EXPECT_EQ(specs[2].output, "p/robust/adversary_paper_r1.ckpt");
  EXPECT_NE(specs[2].seed_salt, specs[1].seed_salt);
  EXPECT_EQ(specs[5].init_checkpoint, "p/robust/adversary_paper_r1.ckpt");
  EXPECT_EQ(
      specs[6].adversary_population,
      (std::vector<std::string>{"p/robust/adversary_r1.ckpt", "p/robust/adversary_paper_r1.ckpt",
                                "p/robust/adversary_r2.ckpt", "p/robust/adversary_paper_r2.ckpt"}));
  EXPECT_EQ(lastRoundAdversary(plan), "p/robust/adversary_r2.ckpt");
}

TEST(RobustCurriculumTest, ExploiterRoundsHuntOnThePaperEncounterAndTheHeroAnswersAll) {
  RobustPlan plan;
  plan.policy_dir = "p";
  plan.rounds = 1;
  plan.paper_layout_adversaries = false;
  plan.exploiter_rounds = 2;
  plan.exploiters_per_round = 2;
  plan.paper_adversary = "p/adversary_phase2.ckpt";
  const auto specs = robustCurriculum(plan);
  // r0, adversary r1, hero r1, then (2 exploiters + hero) per exploiter round.
  ASSERT_EQ(specs.size(), 3u + 2u * 3u);
  const PhaseSpec& ex = specs[3];
  EXPECT_EQ(ex.phase, Phase::kPhase2);
  EXPECT_EQ(ex.scenario_file, plan.exploiter_file);
  EXPECT_TRUE(ex.init_checkpoint.empty());  // fresh, like utm exploit's
  EXPECT_EQ(ex.hero_checkpoint, "p/robust/hero_r1.ckpt");
  EXPECT_NE(ex.seed_salt, specs[4].seed_salt);
  EXPECT_NE(ex.seed_salt, 0u);
  const PhaseSpec& h1 = specs[5];
  EXPECT_EQ(h1.output, "p/robust/hero_h1.ckpt");
  EXPECT_EQ(h1.init_checkpoint, "p/robust/hero_r1.ckpt");
  EXPECT_EQ(h1.mixed_scenarios, plan.hero_paper_files);
  EXPECT_DOUBLE_EQ(h1.mixed_fraction, plan.exploiter_fraction);
  EXPECT_EQ(h1.mixed_population,
            (std::vector<std::string>{"p/robust/exploiter_h1_1.ckpt",
                                      "p/robust/exploiter_h1_2.ckpt", plan.paper_adversary}));
  EXPECT_EQ(h1.adversary_population, (std::vector<std::string>{"p/robust/adversary_r1.ckpt"}));
  // The second round's exploiters hunt the first round's Hero; its Hero answers all four.
  EXPECT_EQ(specs[6].hero_checkpoint, "p/robust/hero_h1.ckpt");
  EXPECT_EQ(specs[8].mixed_population.size(), 5u);
  EXPECT_EQ(specs[8].rounds.size(), 10u);  // 0a, 0, the r1 pair, then every exploiter-round phase
  EXPECT_EQ(lastRoundHero(plan), "p/robust/hero_h2.ckpt");
  EXPECT_EQ(lastRoundAdversary(plan), "p/robust/adversary_r1.ckpt");
  plan.exploiter_rounds = 0;
  EXPECT_EQ(robustCurriculum(plan).size(), 3u);
  EXPECT_EQ(lastRoundHero(plan), "p/robust/hero_r1.ckpt");
  plan.exploiter_rounds = 1;
  plan.exploiter_fraction = 0.0;
  EXPECT_THROW(robustCurriculum(plan), std::invalid_argument);
}

TEST(RobustCurriculumTest, SmallRunTrainsEgoPoliciesWithTheirRounds) {
  const fs::path dir = fs::temp_directory_path() / "utm_robust_smoke";
  fs::remove_all(dir);
  RobustPlan plan;
  plan.scenario_file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/robust.pbtxt";
  plan.policy_dir = dir.string();
  plan.rounds = 1;
  plan.hero_episodes0 = 4;
  plan.adversary_episodes = 3;
  plan.hero_episodes = 3;
  plan.clone_episodes = 2;
  plan.hero_paper_files = {std::string(UTM_SOURCE_DIR) + "/scenarios/stock/scenario1.pbtxt"};
  plan.adversary_paper_files = {std::string(UTM_SOURCE_DIR) + "/scenarios/stock/phase2.pbtxt"};
  plan.paper_fraction = 0.5;
  plan.exploiter_rounds = 1;
  plan.exploiters_per_round = 1;
  plan.exploiter_episodes = 3;
  plan.exploiter_hero_episodes = 4;
  plan.exploiter_file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/phase2.pbtxt";
  plan.paper_adversary = std::string(UTM_SOURCE_DIR) + "/policy/adversary_phase2.ckpt";
  const CloneResult clone = cloneRound0(plan, 1, "test", "none");
  EXPECT_GT(clone.decisions, 20);
  EXPECT_TRUE(fs::exists(robustClonePath(plan)));
  TrainOptions options;
  options.ppo.episodes_per_update = 2;
  for (const PhaseSpec& spec : robustCurriculum(plan)) {
    const PhaseResult r = trainPhase(spec, options);
    EXPECT_EQ(r.episodes, spec.episodes);
  }
  const policy::Checkpoint hero = policy::loadCheckpoint(dir / "robust/hero_r1.ckpt");
  EXPECT_EQ(hero.layout, ObservationLayout::kEgo);
  EXPECT_EQ(hero.obsDim(), kEgoHeroObsDim);
  EXPECT_EQ(hero.features.size(), static_cast<std::size_t>(kEgoHeroObsDim));
  ASSERT_EQ(hero.provenance.rounds.size(), 5u);  // 0a, 0, both adversaries of round 1, hero r1
  EXPECT_NE(hero.provenance.rounds[0].find("cloned from the reference evader"), std::string::npos);
  EXPECT_NE(hero.provenance.rounds[4].find("adversary_r1, adversary_paper_r1"), std::string::npos);
  const policy::Checkpoint final_hero = policy::loadCheckpoint(lastRoundHero(plan));
  EXPECT_EQ(final_hero.obsDim(), kEgoHeroObsDim);
  ASSERT_EQ(final_hero.provenance.rounds.size(), 7u);
  EXPECT_NE(final_hero.provenance.rounds[5].find("exploiter 1 fresh vs frozen hero_r1 on phase2"),
            std::string::npos);
  EXPECT_NE(final_hero.provenance.rounds[6].find("the paper's adversary"), std::string::npos);
  const policy::Checkpoint paper_adv =
      policy::loadCheckpoint(dir / "robust/adversary_paper_r1.ckpt");
  EXPECT_EQ(paper_adv.layout, ObservationLayout::kPaper);
  EXPECT_EQ(paper_adv.obsDim(), kAdversaryObsDim);
  const policy::Checkpoint adv = policy::loadCheckpoint(dir / "robust/adversary_r1.ckpt");
  EXPECT_EQ(adv.role, policy::PolicyRole::kAdversary);
  EXPECT_EQ(adv.obsDim(), kEgoAdversaryObsDim);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace utm::training
