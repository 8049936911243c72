// Provenance facts recorded in trained checkpoints and regression goldens: the command line
// and the source commit.
#pragma once

#include <string>

namespace utm::tools {

/// Remembers argv for commandLine(); call once from main().
void setCommandLine(int argc, char** argv);
/// The program's command line, arguments separated by single spaces.
std::string commandLine();
/// `git rev-parse HEAD` of the source tree the binary was built from ("unknown" when the tree
/// is not a git checkout or git is missing), with "-dirty" when it has uncommitted changes.
std::string gitCommit();
/// `git rev-parse --short HEAD` of the source tree at run time ("unknown" when the tree is not
/// a git checkout or git is missing), with "-dirty" when it has uncommitted changes.
std::string gitShortCommit();

}  // namespace utm::tools
