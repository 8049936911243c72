#include "tools/experiments/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFileTest, ReplacesTheFileAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "utm_atomic_file_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeFileAtomically(dir / "out.csv", "old\n");
  writeFileAtomically(dir / "out.csv", std::string("new\0bytes", 9));
  EXPECT_EQ(slurp(dir / "out.csv"), std::string("new\0bytes", 9));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  EXPECT_EQ(fs::status(dir / "out.csv").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
  fs::remove_all(dir);
}

TEST(AtomicFileTest, MissingFolderIsANamedError) {
  const fs::path target = "/nonexistent-utm-folder/out.json";
  try {
    writeFileAtomically(target, "x");
    FAIL() << "wrote into a missing folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace utm::experiments
