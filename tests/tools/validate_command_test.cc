// `utm validate` and `utm run` on every malformed file of the test data (tests/data/scenarios/
// bad*): exit code 2, one located `FILE:LINE:COL: error: FIELD...` line per file, and nothing
// written. Also the inputs that used to read without limit (`/dev/zero` as a checkpoint).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#ifndef UTM_BINARY
#error "UTM_BINARY (path of the utm executable) must be defined by the build"
#endif

namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(UTM_TEST_DATA) / "scenarios";

std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The .pbtxt files of every tests/data/scenarios/bad* folder, sorted.
std::vector<fs::path> badFiles(const std::string& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kData / folder)) {
    if (entry.path().extension() == ".pbtxt") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class BadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("utm_bad_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }

  struct Result {
    int exit_code = -1;
    std::string out;
    std::string err;
  };

  // Runs `utm ARGS` in the test directory (so relative outputs land in it).
  Result utm(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd " + quote(dir_.string()) + " && " + quote(UTM_BINARY) + " " + args +
                            " >" + quote(out.string()) + " 2>" + quote(err.string()) +
                            " </dev/null";
    const int status = std::system(cmd.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }

  // True when the test directory holds nothing but the empty `out` folder.
  bool nothingWritten() const {
    for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
      if (entry.path() != dir_ / "out") return false;
    }
    return true;
  }

  fs::path dir_;
};

// `utm validate` on all bad files of all folders at once: one located error line per file.
TEST_F(BadInputTest, ValidateLocatesEveryBadFile) {
  std::string args;
  std::vector<fs::path> all;
  for (const char* folder : {"bad", "bad_corridor", "bad_run"}) {
    for (const fs::path& f : badFiles(folder)) {
      args += " " + quote(f.string());
      all.push_back(f);
    }
  }
  ASSERT_GE(all.size(), 130u);
  const Result r = utm("validate" + args);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "") << "a bad file was reported ok";
  for (const fs::path& f : all) {
    // FILE:LINE:COL: error: FIELD (syntax errors: the parser's message, no field).
    const std::regex located(
        "(^|\n)" + std::regex_replace(f.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
        R"(:[1-9]\d*:[1-9]\d*: error: \S)");
    EXPECT_TRUE(std::regex_search(r.err, located)) << f << "\n" << r.err.substr(0, 2000);
  }
}

// `utm run` stops before writing anything: exit 2, located error, no FCD, no summary.
TEST_F(BadInputTest, RunWritesNothingForBadFiles) {
  std::vector<fs::path> files = badFiles("bad_run");
  for (const char* name :
       {"max_steps_huge", "agent_steps_too_many", "voxel_budget", "hero_inside_octomap",
        "name_invalid_utf8", "dt_subnormal", "octree_resolution_huge", "octomap_invalid"}) {
    files.push_back(kData / "bad" / (std::string(name) + ".pbtxt"));
  }
  for (const fs::path& f : files) {
    const Result r = utm("run " + quote(f.string()) +
                         " --json --fcd-output out/run.fcd.xml --summary-json out/run.json");
    EXPECT_EQ(r.exit_code, 2) << f << ": " << r.err;
    EXPECT_EQ(r.err.rfind(f.string() + ":", 0), 0u) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(^[^:]+:[1-9]\d*:[1-9]\d*: error: )")))
        << r.err;
    EXPECT_EQ(r.out, "") << f;
    EXPECT_TRUE(nothingWritten()) << f;
  }
}

// Many episodes of a long valid scenario: the FCD it would write is refused before simulating.
TEST_F(BadInputTest, RunRefusesAnFcdOutputAboveTheLimit) {
  const fs::path file = dir_ / "long.pbtxt";
  std::ofstream(file) << "airspace { min { x: -10 y: -10 z: 0 } max { x: 30 y: 30 z: 20 } }\n"
                         "agent { id: \"hero\" role: HERO start { x: 0 y: 0 z: 0 }\n"
                         "        goal { x: 20.3 y: 20.3 z: 0 } }\n"
                         "simulation { max_steps: 1000000 }\n";
  const Result r = utm("run long.pbtxt --episodes 10 --fcd-output out/long.fcd.xml");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("long.pbtxt:4:14: error: simulation.max_steps = 1000000: 10 "
                        "episode(s) x 1000000 steps x 1 drones could write",
                        0),
            0u)
      << r.err;
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

// Devices are refused before reading (they used to be read without limit).
TEST_F(BadInputTest, DevicesFailFast) {
  const std::string corridor =
      std::string(UTM_SOURCE_DIR) + "/scenarios/corridors/corridor_low.pbtxt";
  const Result policy = utm("sweep " + quote(corridor) +
                            " --densities 1 --seeds 1 --fleet-policy /dev/zero --out out/sweep");
  EXPECT_NE(policy.exit_code, 0);
  EXPECT_NE(policy.err.find("/dev/zero: cannot read checkpoint: not a regular file"),
            std::string::npos)
      << policy.err;
  const Result sweep = utm("sweep /dev/zero --densities 1 --out out/sweep");
  EXPECT_NE(sweep.exit_code, 0);
  EXPECT_NE(sweep.err.find("/dev/zero: error: cannot read file: it is a device"), std::string::npos)
      << sweep.err;
  const Result validate = utm("validate /dev/zero");
  EXPECT_EQ(validate.exit_code, 2);
  EXPECT_NE(validate.err.find("/dev/zero: error: cannot read file: it is a device"),
            std::string::npos)
      << validate.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "sweep" / "sweep.csv"));
}

}  // namespace
