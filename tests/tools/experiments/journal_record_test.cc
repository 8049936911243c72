#include "tools/experiments/journal_record.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "tools/experiments/atomic_file.h"

namespace utm::experiments {
namespace {

namespace fs = std::filesystem;

class JournalRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / "utm_journal_record_test";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(JournalRecordTest, ValuesReadBackBitExact) {
  RecordWriter w("UTMTEST1");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.u64(~std::uint64_t{0});
  w.i64(-5);
  w.f64(nan);
  w.f64(-0.0);
  w.f32(1.0f / 3.0f);
  const std::string bytes("a,\"b\"\n\xff\x00<&", 10);
  w.str(bytes);
  writeFileAtomically(dir_ / "r", w.finish());

  RecordReader r(dir_ / "r", "UTMTEST1");
  EXPECT_EQ(r.u64(), ~std::uint64_t{0});
  EXPECT_EQ(r.i64(), -5);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.f64()), std::bit_cast<std::uint64_t>(nan));
  EXPECT_TRUE(std::signbit(r.f64()));
  EXPECT_EQ(r.f32(), 1.0f / 3.0f);
  EXPECT_EQ(r.str(), bytes);
  r.expectEnd();
  EXPECT_THROW(r.u64(), std::runtime_error);  // past the end
}

TEST_F(JournalRecordTest, DamagedOrForeignRecordsAreRefused) {
  RecordWriter w("UTMTEST1");
  w.str("payload");
  const std::string good = w.finish();
  writeFileAtomically(dir_ / "r", good);
  EXPECT_THROW(RecordReader(dir_ / "r", "UTMOTHER"), std::runtime_error);

  std::string flipped = good;
  flipped[10] ^= 1;
  writeFileAtomically(dir_ / "r", flipped);
  try {
    RecordReader r(dir_ / "r", "UTMTEST1");
    FAIL() << "a damaged record was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find((dir_ / "r").string()), std::string::npos);
  }
  writeFileAtomically(dir_ / "r", good.substr(0, good.size() - 3));
  EXPECT_THROW(RecordReader(dir_ / "r", "UTMTEST1"), std::runtime_error);
  EXPECT_THROW(RecordReader(dir_ / "missing", "UTMTEST1"), std::runtime_error);
}

}  // namespace
}  // namespace utm::experiments
