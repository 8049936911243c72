#include "tools/experiments/checksum.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

std::uint64_t hashOf(std::string_view s) {
  return fnv1a64({reinterpret_cast<const unsigned char*>(s.data()), s.size()});
}

TEST(ChecksumTest, Fnv1a64MatchesTheReferenceVectors) {
  // Test vectors of the FNV reference implementation (Fowler/Noll/Vo).
  EXPECT_EQ(hashOf(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(hashOf("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(hashOf("foobar"), 0x85944171f73967e8ull);
}

TEST(ChecksumTest, FileChecksumFollowsTheBytes) {
  const fs::path f = fs::temp_directory_path() / "utm_checksum_test.bin";
  std::ofstream(f, std::ios::binary) << "foobar";
  EXPECT_EQ(fileChecksum(f), "fnv1a64:85944171f73967e8");
  std::ofstream(f, std::ios::binary) << "foobaR";
  EXPECT_NE(fileChecksum(f), "fnv1a64:85944171f73967e8");
  fs::remove(f);
  EXPECT_THROW(fileChecksum(f), std::runtime_error);
}

}  // namespace
}  // namespace utm::experiments
