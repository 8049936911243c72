// A small version of `utm train --robust`: round 0 and one adversarial round at a few episodes
// each, on the stock generated-encounter file.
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
  ASSERT_EQ(hero.provenance.rounds.size(), 4u);
  EXPECT_NE(hero.provenance.rounds[0].find("cloned from the reference evader"), std::string::npos);
  EXPECT_NE(hero.provenance.rounds[3].find("adversary_r1"), std::string::npos);
  const policy::Checkpoint adv = policy::loadCheckpoint(dir / "robust/adversary_r1.ckpt");
  EXPECT_EQ(adv.role, policy::PolicyRole::kAdversary);
  EXPECT_EQ(adv.obsDim(), kEgoAdversaryObsDim);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace utm::training
