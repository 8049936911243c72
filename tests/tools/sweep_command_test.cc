// Runs the real `utm sweep` program: argument errors exit non-zero, a run writes its files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/tools/utm_process.h"

namespace {

namespace fs = std::filesystem;
using utm::test::runUtm;

TEST(SweepCommandTest, WritesCsvAndJson) {
  const fs::path dir = fs::temp_directory_path() / "utm_sweep_command_test";
  fs::remove_all(dir);
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_01_f4.corridor.pbtxt";
  ASSERT_EQ(runUtm("sweep " + corridor +
                   " --densities 2 --controller none --interceptor pursuit --no-plots --out " +
                   dir.string()),
            0);
  EXPECT_TRUE(fs::exists(dir / "sweep.csv"));
  EXPECT_TRUE(fs::exists(dir / "sweep.json"));
  EXPECT_TRUE(fs::exists(dir / "sweep_parameters.csv"));
  EXPECT_TRUE(fs::exists(dir / "sweep_runs.csv"));
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  fs::remove_all(dir);
}

TEST(SweepCommandTest, ExplicitFlagsOverrideTheProtocol) {
  const fs::path dir = fs::temp_directory_path() / "utm_sweep_command_protocol_test";
  fs::remove_all(dir);
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_01_f4.corridor.pbtxt";
  ASSERT_EQ(runUtm("sweep " + corridor +
                   " --protocol standard --densities 2 --seeds 2 --controller none "
                   "--interceptor pursuit --no-plots --out " +
                   dir.string()),
            0);
  std::ifstream f(dir / "sweep.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["seeds"], 2);
  ASSERT_EQ(j["rows"].size(), 1u);  // one density, one controller
  EXPECT_EQ(j["rows"][0]["controller"], "none");
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["dep_reference"], "none");
  fs::remove_all(dir);
}

TEST(SweepCommandTest, RejectsBadInput) {
  EXPECT_EQ(runUtm("sweep /nonexistent.pbtxt --densities 4 --out /tmp/x --no-plots"), 2);
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_01_f4.corridor.pbtxt";
  EXPECT_EQ(runUtm("sweep " + corridor + " --densities 0 --out /tmp/x --no-plots"), 2);
  EXPECT_EQ(runUtm("sweep " + corridor + " --densities 4 --controller rvo --out /tmp/x --no-plots"),
            2);
  const std::string none = "sweep " + corridor + " --densities 4 --controller none --no-plots ";
  EXPECT_EQ(runUtm(none + "--out /tmp/x --interceptor scripted"), 2);
  EXPECT_EQ(runUtm(none + "--out /tmp/x --steady-fraction 0"), 2);
  EXPECT_EQ(runUtm(none + "--out /tmp/x --steady-fraction 1.5"), 2);
  EXPECT_EQ(runUtm(none + "--out /tmp/x --protocol fancy"), 2);
  EXPECT_EQ(runUtm(none + "--out /tmp/x --xai-samples -1"), 2);
  // Neither --densities nor --protocol.
  EXPECT_EQ(runUtm("sweep " + corridor + " --controller none --no-plots --out /tmp/x"), 2);
  EXPECT_EQ(runUtm(none + "--out /tmp/x --adversary-policy /nonexistent.ckpt"), 2);
  // A Hero checkpoint is not an Adversary policy.
  EXPECT_EQ(runUtm(none + "--out /tmp/x --adversary-policy " + std::string(UTM_SOURCE_DIR) +
                   "/policy/paper/hero_scenario2.ckpt"),
            2);
}

}  // namespace
