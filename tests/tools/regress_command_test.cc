// Runs the real `utm regress` program: --update needs --reason, and the golden files it writes
// record the reason, the source commit and the command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/tools/utm_process.h"

namespace {

namespace fs = std::filesystem;
using utm::test::runUtm;

TEST(RegressCommandTest, UpdateNeedsAReasonAndRecordsProvenance) {
  const fs::path dir = fs::temp_directory_path() / "utm_regress_command_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(fs::path(UTM_SOURCE_DIR) / "scenarios/regression/phase1_seed3.pbtxt",
                dir / "p.pbtxt");
  EXPECT_EQ(runUtm("regress " + dir.string()), 1);  // no golden yet
  EXPECT_EQ(runUtm("regress " + dir.string() + " --update"), 2);
  EXPECT_EQ(runUtm("regress " + dir.string() + " --update --reason ''"), 2);
  EXPECT_FALSE(fs::exists(dir / "p.golden.json"));
  ASSERT_EQ(runUtm("regress " + dir.string() + " --update --reason 'first golden'"), 0);
  nlohmann::json g;
  std::ifstream(dir / "p.golden.json") >> g;
  ASSERT_TRUE(g.contains("provenance"));
  EXPECT_EQ(g["provenance"]["reason"], "first golden");
  const std::string commit = g["provenance"]["commit"];
  EXPECT_FALSE(commit.empty());
  EXPECT_NE(g["provenance"]["command"].get<std::string>().find("regress"), std::string::npos);
  EXPECT_EQ(runUtm("regress " + dir.string()), 0);
  fs::remove_all(dir);
}

}  // namespace
