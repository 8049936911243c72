// Crash-safe file output: the bytes go to a temporary file in the target's folder, which is
// flushed to disk (fsync), renamed over the target and the folder synced, so a reader (or a run
// resumed after SIGKILL or power loss) sees either the old file or the whole new one, never a
// part (policy/checkpoint.cc writes checkpoints the same way).
#pragma once

#include <filesystem>
#include <string_view>

namespace utm::experiments {

/// Replaces `path` by `bytes` atomically (mode 0644). The temporary file is
/// `.NAME.tmp.XXXXXX` beside `path` and is removed on failure. Throws std::runtime_error
/// naming `path` and the failing step (create, write, fsync, rename).
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace utm::experiments
