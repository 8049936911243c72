// Checksums of files whose bytes a result depends on (e.g. the policy checkpoint a regression
// case flies), so that a golden can tell a changed input from a changed engine.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace utm::experiments {

/// 64-bit FNV-1a hash of `bytes` (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
/// Stable across platforms and runs; not a cryptographic hash.
std::uint64_t fnv1a64(std::span<const unsigned char> bytes);

/// "fnv1a64:" followed by the 16 lower-case hex digits of fnv1a64 over the whole file.
/// Throws std::runtime_error (naming `file`) when the file cannot be read.
std::string fileChecksum(const std::filesystem::path& file);

}  // namespace utm::experiments
