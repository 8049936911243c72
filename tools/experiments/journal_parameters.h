// The recorded parameters of a run journal (tools/experiments/sweep_journal.h,
// regress_journal.h): a text file of "key=value" lines that a resumed run must match exactly.
#pragma once

#include <filesystem>
#include <string>

namespace utm::experiments {

/// fileChecksum of `file`, or `fallback` when it is not a regular readable file (hashing a
/// device would never end; the loaders report such files themselves).
std::string checksumOr(const std::filesystem::path& file, const std::string& fallback);

/// Throws std::invalid_argument naming `file` and the first differing line unless the
/// parameters recorded in `file` equal `asked`; `run` names the run in the message ("sweep").
void checkRecordedParameters(const std::filesystem::path& file, const std::string& asked,
                             const std::string& run);

}  // namespace utm::experiments
