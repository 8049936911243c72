#include "tools/data_paths.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace utm::tools {
namespace {

namespace fs = std::filesystem;

// A scratch prefix with bin/ and, on request, share/utm/policy/.
class DataPathsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("utm_data_paths_" +
             std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "prefix" / "bin");
    fs::create_directories(root_ / "source" / "policy");
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path exe() const { return root_ / "prefix" / "bin" / "utm"; }
  fs::path source() const { return root_ / "source"; }
  fs::path share() const { return root_ / "prefix" / "share" / "utm"; }

  fs::path root_;
};

TEST_F(DataPathsTest, InstalledShareDirWinsOverTheSourceTree) {
  EXPECT_EQ(findDataDir(nullptr, exe(), source()), source());  // no share/utm yet: build tree
  fs::create_directories(share() / "policy");
  EXPECT_EQ(findDataDir(nullptr, exe(), source()), share());
}

TEST_F(DataPathsTest, EnvironmentOverridesAndEmptyMeansUnset) {
  fs::create_directories(share() / "policy");
  EXPECT_EQ(findDataDir("/opt/data", exe(), source()), fs::path("/opt/data"));
  EXPECT_EQ(findDataDir("", exe(), source()), share());
}

TEST_F(DataPathsTest, WithoutDataTheWorkingDirectoryIsUsed) {
  fs::remove_all(source());
  EXPECT_EQ(findDataDir(nullptr, exe(), source()), fs::path("."));
  EXPECT_EQ(findDataDir(nullptr, "", source()), fs::path("."));
}

TEST(DataPathsProcessTest, TheTestBinaryFindsTheSourceTree) {
  // The test binary lives in the build tree: the source tree it was built from is its data.
  if (const char* env = std::getenv("UTM_DATA_DIR"); env != nullptr && *env != '\0') {
    GTEST_SKIP() << "UTM_DATA_DIR is set";
  }
  EXPECT_EQ(dataDir(), fs::path(UTM_SOURCE_DIR));
  EXPECT_EQ(shippedPath("policy/hero_corridor.ckpt"),
            (fs::path(UTM_SOURCE_DIR) / "policy/hero_corridor.ckpt").string());
  EXPECT_EQ(shippedPath("/abs/file"), "/abs/file");
}

}  // namespace
}  // namespace utm::tools
