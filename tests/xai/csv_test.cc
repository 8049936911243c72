#include "xai/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace utm::xai {
namespace {

TEST(CsvTest, WriteAndReadBack) {
  const auto path = (std::filesystem::temp_directory_path() / "xai_csv_test.csv").string();
  {
    CsvWriter w(path, "a,b,c");
    w.row(1, std::string("x"), 0.1);
    w.row(-2, "y", std::numeric_limits<double>::quiet_NaN());
    w.row(3, "hostile, \"quoted\"\nname", 1.0);
    w.close();
  }
  const CsvTable t = readCsv(path);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[2][1], "hostile, \"quoted\"\nname");
  EXPECT_EQ(t.line_of_row[2], 4);
  EXPECT_DOUBLE_EQ(t.number(2, 2), 1.0);
  EXPECT_EQ(t.column("b"), 1);
  EXPECT_DOUBLE_EQ(t.number(0, 2), 0.1);
  EXPECT_TRUE(std::isnan(t.number(1, 2)));
  EXPECT_THROW(t.number(0, 1), std::invalid_argument);
  EXPECT_THROW(t.column("zzz"), std::invalid_argument);
  {
    std::ofstream bad(path);
    bad << "a,b\n1,2\n3\n";
  }
  try {
    readCsv(path);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  {
    std::ofstream bad(path);
    bad << "a,b\n1,\"open\n";
  }
  EXPECT_THROW(readCsv(path), std::invalid_argument);
  std::filesystem::remove(path);
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(0.25), "0.25");
}

}  // namespace
}  // namespace utm::xai
