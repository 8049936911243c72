// Runs the real `utm` program (UTM_BINARY) for command-level tests.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace utm::test {

/// Runs `utm ARGS` with stdout and stderr discarded; returns its exit code (-1 when it did not
/// exit normally, e.g. killed by a signal).
inline int runUtm(const std::string& args) {
  const std::string cmd = std::string(UTM_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Starts `utm ARGS...` in the background with stdout and stderr going to `stdout_file` and
/// `stderr_file` (/dev/null by default); returns its pid (for kill and waitUtm).
inline pid_t spawnUtm(std::vector<std::string> args, const std::string& stdout_file = "/dev/null",
                      const std::string& stderr_file = "/dev/null") {
  args.insert(args.begin(), UTM_BINARY);
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int out = ::open(stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) _exit(126);
    ::dup2(out, 1);
    ::dup2(err, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for `pid`; returns its exit code (-1 when it did not exit normally).
inline int waitUtm(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace utm::test
