// Runs the real `utm` program (UTM_BINARY) for command-level tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace utm::test {

/// Runs `utm ARGS` with stdout and stderr discarded; returns its exit code (-1 when it did not
/// exit normally, e.g. killed by a signal).
inline int runUtm(const std::string& args) {
  const std::string cmd = std::string(UTM_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace utm::test
