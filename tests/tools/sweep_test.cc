// Runs the real `utm sweep` and `utm regress` programs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args) {
  const std::string cmd = std::string(UTM_BINARY) + " " + args + " > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

TEST(SweepCommandTest, ResultsAreIdenticalAtOneAndTwoThreads) {
  const fs::path dir = fs::temp_directory_path() / "utm_sweep_test";
  fs::remove_all(dir);
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_07_f16.corridor.pbtxt";
  const std::string common = corridor +
                             " --densities 4,8,12 --seeds 2 --controller mvp --controller none "
                             "--no-plots --out ";
  ASSERT_EQ(run("sweep " + common + (dir / "t1").string() + " --threads 1"), 0);
  ASSERT_EQ(run("sweep " + common + (dir / "t2").string() + " --threads 2"), 0);
  const std::string a = slurp(dir / "t1" / "sweep.csv"), b = slurp(dir / "t2" / "sweep.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  // 3 densities x 2 controllers + header.
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 7);
  EXPECT_NE(a.find("intrusion_prevention_rate"), std::string::npos);
  EXPECT_EQ(slurp(dir / "t1" / "sweep.json"), slurp(dir / "t2" / "sweep.json"));
  fs::remove_all(dir);
}

TEST(SweepCommandTest, RejectsBadInput) {
  EXPECT_NE(run("sweep /nonexistent.pbtxt --densities 4 --out /tmp/x --no-plots"), 0);
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_01_f4.corridor.pbtxt";
  EXPECT_NE(run("sweep " + corridor + " --densities 0 --out /tmp/x --no-plots"), 0);
  EXPECT_NE(run("sweep " + corridor + " --densities 4 --controller orca --out /tmp/x --no-plots"),
            0);
  const std::string none = "sweep " + corridor + " --densities 4 --controller none --no-plots ";
  EXPECT_NE(run(none + "--out /tmp/x --interceptor scripted"), 0);
  EXPECT_NE(run(none + "--out /tmp/x --adversary-policy /nonexistent.ckpt"), 0);
  // A Hero checkpoint is not an Adversary policy.
  EXPECT_NE(run(none + "--out /tmp/x --adversary-policy " + std::string(UTM_SOURCE_DIR) +
                "/policy/hero_scenario2.ckpt"),
            0);
}

TEST(RegressCommandTest, DetectsAMovedMetricAndUpdates) {
  const fs::path dir = fs::temp_directory_path() / "utm_regress_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path src = fs::path(UTM_SOURCE_DIR) / "scenarios/regression";
  fs::copy_file(src / "corridor_02_f8.corridor.pbtxt", dir / "c.corridor.pbtxt");
  fs::copy_file(src / "phase2_seed3.pbtxt", dir / "p.pbtxt");
  EXPECT_NE(run("regress " + dir.string()), 0);  // no goldens yet
  ASSERT_EQ(run("regress " + dir.string() + " --update"), 0);
  EXPECT_EQ(run("regress " + dir.string()), 0);
  // Tamper with one golden value: the suite must fail.
  std::string g = slurp(dir / "c.corridor.golden.json");
  const auto pos = g.find("\"mvp.steps\": ");
  ASSERT_NE(pos, std::string::npos);
  g.insert(pos + 13, "1");
  std::ofstream(dir / "c.corridor.golden.json") << g;
  EXPECT_NE(run("regress " + dir.string()), 0);
  fs::remove_all(dir);
}

}  // namespace
