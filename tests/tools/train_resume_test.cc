// `utm train` interrupted by SIGKILL after a resume checkpoint continues with --resume and ends
// with exactly the weights and training log of an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "policy/checkpoint.h"

namespace {

namespace fs = std::filesystem;

pid_t spawnTrain(const fs::path& dir, bool resume) {
  std::vector<std::string> args = {UTM_BINARY,
                                   "train",
                                   "--phase",
                                   "1",
                                   "--episodes",
                                   "120",
                                   "--seed",
                                   "5",
                                   "--threads",
                                   "2",
                                   "--checkpoint-every",
                                   "1",
                                   "--policy-dir",
                                   dir.string(),
                                   "--scenario-dir",
                                   std::string(UTM_SOURCE_DIR) + "/scenarios/stock"};
  if (resume) args.push_back("--resume");
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(TrainResumeTest, KilledRunResumesToTheUninterruptedResult) {
  const fs::path base = fs::temp_directory_path() / "utm_train_resume";
  fs::remove_all(base);
  const fs::path full = base / "full";
  const fs::path killed = base / "killed";
  fs::create_directories(full);
  fs::create_directories(killed);

  ASSERT_EQ(waitExit(spawnTrain(full, false)), 0);

  const pid_t pid = spawnTrain(killed, false);
  const fs::path resume_file = killed / "hero_phase1.ckpt.resume";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(resume_file) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(fs::exists(resume_file)) << "no resume checkpoint appeared";
  kill(pid, SIGKILL);
  waitExit(pid);
  ASSERT_FALSE(fs::exists(killed / "hero_phase1.ckpt")) << "the run finished before the kill";
  const utm::policy::Checkpoint partial = utm::policy::loadCheckpoint(resume_file.string());
  EXPECT_GT(partial.provenance.episodes_trained, 0u);
  EXPECT_LT(partial.provenance.episodes_trained, 120u);

  ASSERT_EQ(waitExit(spawnTrain(killed, true)), 0);
  EXPECT_FALSE(fs::exists(resume_file));
  const auto a = utm::policy::loadCheckpoint((full / "hero_phase1.ckpt").string());
  const auto b = utm::policy::loadCheckpoint((killed / "hero_phase1.ckpt").string());
  ASSERT_EQ(a.policy.params().size(), b.policy.params().size());
  for (size_t i = 0; i < a.policy.params().size(); ++i) {
    ASSERT_EQ(a.policy.params()[i], b.policy.params()[i]) << "policy parameter " << i;
  }
  for (size_t i = 0; i < a.value.params().size(); ++i) {
    ASSERT_EQ(a.value.params()[i], b.value.params()[i]) << "value parameter " << i;
  }
  EXPECT_EQ(a.provenance.final_metrics, b.provenance.final_metrics);
  EXPECT_EQ(slurp(full / "train_phase1.csv"), slurp(killed / "train_phase1.csv"));
  fs::remove_all(base);
}

}  // namespace
