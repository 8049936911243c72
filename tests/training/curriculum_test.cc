// Smoke run of every curriculum phase at a tiny episode count, on the stock scenario files.
#include "training/curriculum.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "policy/checkpoint.h"

namespace utm::training {
namespace {

namespace fs = std::filesystem;

int countLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(CurriculumTest, EveryPhaseTrainsAndWritesCheckpointLogAndProvenance) {
  const fs::path dir = fs::temp_directory_path() / "utm_curriculum_smoke";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto specs =
      stockCurriculum(std::string(UTM_SOURCE_DIR) + "/scenarios/stock", dir.string(), 0.003);
  ASSERT_EQ(specs.size(), 4u);
  TrainOptions opt;
  opt.seed = 7;
  opt.envs = 2;
  opt.threads = 2;
  opt.command_line = "curriculum_test";
  opt.git_commit = "test";
  for (const PhaseSpec& spec : specs) {
    SCOPED_TRACE(phaseName(spec.phase));
    std::uint64_t last_episode = 0;
    const PhaseResult r = trainPhase(spec, opt, [&](const PhaseProgress& p) {
      EXPECT_EQ(p.episode, last_episode + 1);
      last_episode = p.episode;
    });
    EXPECT_EQ(r.episodes, spec.episodes);
    EXPECT_EQ(last_episode, spec.episodes);
    ASSERT_TRUE(fs::exists(spec.output));
    EXPECT_FALSE(fs::exists(spec.output + ".resume"));
    EXPECT_EQ(countLines(spec.log_csv), static_cast<int>(spec.episodes) + 1);
    const policy::Checkpoint ck = policy::loadCheckpoint(spec.output);
    EXPECT_EQ(ck.provenance.episodes_trained, spec.episodes);
    EXPECT_EQ(ck.provenance.phase, phaseName(spec.phase));
    EXPECT_EQ(ck.provenance.seed, 7u);
    EXPECT_EQ(ck.provenance.command_line, "curriculum_test");
    EXPECT_EQ(ck.role, spec.phase == Phase::kPhase2 ? policy::PolicyRole::kAdversary
                                                    : policy::PolicyRole::kHero);
    EXPECT_EQ(ck.obsDim(), spec.phase == Phase::kPhase2 ? 18 : 36);
    EXPECT_EQ(static_cast<int>(ck.features.size()), ck.obsDim());
    EXPECT_EQ(ck.provenance.final_metrics.count("goal_rate_100"), 1u);
  }
  fs::remove_all(dir);
}

TEST(CurriculumTest, PhaseThreeStartsFromThePhaseOneHero) {
  const fs::path dir = fs::temp_directory_path() / "utm_curriculum_init";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto specs =
      stockCurriculum(std::string(UTM_SOURCE_DIR) + "/scenarios/stock", dir.string(), 0.002);
  TrainOptions opt;
  trainPhase(specs[0], opt);
  trainPhase(specs[1], opt);
  // Zero episodes of Scenario 1: the written checkpoint must be the Phase 1 Hero unchanged.
  specs[2].episodes = 0;
  trainPhase(specs[2], opt);
  const policy::Checkpoint p1 = policy::loadCheckpoint(specs[0].output);
  const policy::Checkpoint s1 = policy::loadCheckpoint(specs[2].output);
  ASSERT_EQ(p1.policy.params().size(), s1.policy.params().size());
  for (size_t i = 0; i < p1.policy.params().size(); ++i) {
    ASSERT_EQ(p1.policy.params()[i], s1.policy.params()[i]) << "parameter " << i;
  }
  fs::remove_all(dir);
}

// The corridor phase at a tiny scale: fine-tunes a copy of the shipped Scenario 2 Hero in a
// small regression corridor and writes a Hero checkpoint with the template-frame schema.
TEST(CurriculumTest, CorridorPhaseFineTunesTheScenarioTwoHero) {
  const fs::path dir = fs::temp_directory_path() / "utm_curriculum_corridor";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string src(UTM_SOURCE_DIR);
  fs::create_directories(dir / "paper");
  fs::copy_file(src + "/policy/paper/hero_scenario2.ckpt", dir / "paper" / "hero_scenario2.ckpt");
  PhaseSpec spec = corridorPhase(src + "/scenarios/regression/corridor_04_f8.corridor.pbtxt",
                                 dir.string(), 0.002);
  ASSERT_EQ(spec.episodes, 12u);
  spec.pool_flights = {8};
  spec.pool_seeds = 2;
  TrainOptions opt;
  opt.seed = 3;
  const PhaseResult r = trainPhase(spec, opt);
  EXPECT_EQ(r.episodes, 12u);
  EXPECT_EQ(countLines(spec.log_csv), 13);
  const policy::Checkpoint init = policy::loadCheckpoint(spec.init_checkpoint);
  const policy::Checkpoint ck = policy::loadCheckpoint(spec.output);
  EXPECT_EQ(ck.role, policy::PolicyRole::kHero);
  EXPECT_EQ(ck.provenance.phase, "corridor");
  ASSERT_EQ(ck.features.size(), init.features.size());
  for (std::size_t k = 0; k < ck.features.size(); ++k) {
    EXPECT_EQ(ck.features[k].name, init.features[k].name);
  }
  // Fine-tuned, not copied: at least one weight moved.
  bool moved = false;
  for (std::size_t i = 0; i < ck.policy.params().size(); ++i) {
    moved = moved || ck.policy.params()[i] != init.policy.params()[i];
  }
  EXPECT_TRUE(moved);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace utm::training
