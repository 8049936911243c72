#include "tools/viewer/sweep_replay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "tools/experiments/sweep.h"
#include "tools/viewer/fcd_reader.h"
#include "tools/viewer/replay_conflicts.h"

namespace utm::viewer {
namespace {

namespace fs = std::filesystem;

double metric(const experiments::SweepRun& run, const std::string& name) {
  for (const auto& [k, v] : run.metrics) {
    if (k == name) return v;
  }
  ADD_FAILURE() << "no metric " << name;
  return -1;
}

// A small sweep of the low-density stock corridor (rule-based and fleet-policy controllers),
// written to a folder as `utm sweep` does.
class SweepReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    experiments::SweepConfig c;
    c.corridor = std::string(UTM_SOURCE_DIR) + "/scenarios/corridors/corridor_low.pbtxt";
    c.densities = {8};
    c.modes = {policy::AvoidanceMode::kNone, policy::AvoidanceMode::kMvp,
               policy::AvoidanceMode::kFleet, policy::AvoidanceMode::kHybrid};
    c.fleet_policy = std::string(UTM_SOURCE_DIR) + "/policy/hero_fleet.ckpt";
    c.interceptors = policy::InterceptorMode::kPursuit;
    c.xai_samples = 0;
    result_ = new experiments::SweepResult(experiments::runSweep(c));
    // One folder per process: ctest -j runs this suite's tests as concurrent processes, and
    // each one's TearDownTestSuite removes its folder.
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("utm_sweep_replay_test_" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    std::ofstream(*dir_ / "sweep.json") << experiments::sweepJson(*result_).dump();
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  static experiments::SweepResult* result_;
  static fs::path* dir_;
};

experiments::SweepResult* SweepReplayTest::result_ = nullptr;
fs::path* SweepReplayTest::dir_ = nullptr;

TEST_F(SweepReplayTest, ReFlownRunHasTheSweepsEvents) {
  for (const experiments::SweepRun& run : result_->runs) {
    SweepRunChoice choice;
    choice.controller = policy::avoidanceModeName(run.mode);
    const Replay r = replaySweepRun(dir_->string(), choice);
    const ReplayConflicts c = detectReplayConflicts(r);
    SCOPED_TRACE(choice.controller);
    EXPECT_EQ(c.loss_events, metric(run, "loss_events"));
    EXPECT_EQ(c.nmac_events, metric(run, "nmac_events"));
    EXPECT_EQ(c.collisions, metric(run, "collisions"));
    EXPECT_GT(c.loss_events + c.conflicts, 0);  // the run has traffic to show
    EXPECT_EQ(static_cast<int>(r.drones.size()), metric(run, "drones"));
    EXPECT_TRUE(r.airspace.has_value());
    EXPECT_EQ(r.obstacles.size(), 3u);
    EXPECT_EQ(r.partner.size(), r.drones.size());
  }
}

TEST_F(SweepReplayTest, ChoicesTheSweepDidNotRunAreErrors) {
  SweepRunChoice choice;
  choice.density = 9;
  EXPECT_THROW(replaySweepRun(dir_->string(), choice), ViewInputError);
  choice = {};
  choice.controller = "orca";
  EXPECT_THROW(replaySweepRun(dir_->string(), choice), ViewInputError);
  choice = {};
  choice.seed = 1;
  EXPECT_THROW(replaySweepRun(dir_->string(), choice), ViewInputError);
  EXPECT_THROW(replaySweepRun("/nonexistent", {}), ViewInputError);
}

TEST_F(SweepReplayTest, ANewerSweepFormatIsRefusedAtItsVersion) {
  const fs::path dir = *dir_ / "newer";
  fs::create_directories(dir);
  nlohmann::json j = experiments::sweepJson(*result_);
  j["format_version"] = experiments::kSweepFormatVersion + 1;
  const std::string text = j.dump(1);  // one top-level member per line, indented by one
  std::ofstream(dir / "sweep.json") << text;
  const auto line =
      1 + std::count(text.begin(), text.begin() + text.find("\"format_version\""), '\n');
  try {
    replaySweepRun(dir.string(), {});
    ADD_FAILURE() << "a newer sweep.json was replayed";
  } catch (const ViewInputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "sweep.json").string() + ":" + std::to_string(line) +
                                         ":20: error: format_version 2 is newer than this "
                                         "utm supports (1)");
  }
}

}  // namespace
}  // namespace utm::viewer
