#include "tools/interop/traci/storage.h"

#include <gtest/gtest.h>
#include <libsumo/TraCIConstants.h>

#include <cmath>
#include <limits>
#include <vector>

namespace utm::traci {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(WriterTest, IntIsBigEndian) {
  Writer w;
  w.Int(0x01020304);
  w.Int(-2);
  EXPECT_EQ(w.bytes(), (Bytes{1, 2, 3, 4, 0xff, 0xff, 0xff, 0xfe}));
}

TEST(WriterTest, DoubleIsBigEndianIeee754) {
  Writer w;
  w.Double(1.0);
  w.Double(-2.5);
  EXPECT_EQ(w.bytes(), (Bytes{0x3f, 0xf0, 0, 0, 0, 0, 0, 0, 0xc0, 0x04, 0, 0, 0, 0, 0, 0}));
}

TEST(WriterTest, StringAndListLayout) {
  Writer w;
  w.String("ab");
  w.StringList({"x", ""});
  EXPECT_EQ(w.bytes(), (Bytes{0, 0, 0, 2, 'a', 'b', 0, 0, 0, 2, 0, 0, 0, 1, 'x', 0, 0, 0, 0}));
}

TEST(WriterTest, TypedValuesCarryTraciTypeIds) {
  Writer w;
  w.TypedInt(7);
  w.TypedDouble(0.0);
  w.TypedString("");
  w.Position3D(1, 2, 3);
  const Bytes& b = w.bytes();
  ASSERT_EQ(b.size(), 5u + 9u + 5u + 25u);
  EXPECT_EQ(b[0], libsumo::TYPE_INTEGER);
  EXPECT_EQ(b[5], libsumo::TYPE_DOUBLE);
  EXPECT_EQ(b[14], libsumo::TYPE_STRING);
  EXPECT_EQ(b[19], libsumo::POSITION_3D);
}

TEST(WriterTest, PatchIntOverwritesInPlace) {
  Writer w;
  w.UByte(9);
  w.Int(0);
  w.PatchInt(1, 258);
  EXPECT_EQ(w.bytes(), (Bytes{9, 0, 0, 1, 2}));
}

TEST(ReaderTest, RoundTripsEveryType) {
  Writer w;
  w.UByte(250);
  w.Byte(-3);
  w.Int(std::numeric_limits<std::int32_t>::min());
  w.Double(-1e-300);
  w.Double(std::numeric_limits<double>::infinity());
  w.String(std::string("n\0ul", 4));
  w.StringList({"a", "bc", ""});
  w.TypedInt(-5);
  w.TypedDouble(3.25);
  w.TypedString("id");
  w.UByte(libsumo::TYPE_BYTE);
  w.Byte(-1);
  w.UByte(libsumo::TYPE_UBYTE);
  w.UByte(200);
  w.UByte(libsumo::TYPE_COMPOUND);
  w.Int(3);
  Reader r(w.bytes());
  EXPECT_EQ(r.UByte(), 250);
  EXPECT_EQ(r.Byte(), -3);
  EXPECT_EQ(r.Int(), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(r.Double(), -1e-300);
  EXPECT_TRUE(std::isinf(r.Double()));
  EXPECT_EQ(r.String(), std::string("n\0ul", 4));
  EXPECT_EQ(r.StringList(), (std::vector<std::string>{"a", "bc", ""}));
  EXPECT_EQ(r.TypedInt(), -5);
  EXPECT_EQ(r.TypedDouble(), 3.25);
  EXPECT_EQ(r.TypedString(), "id");
  EXPECT_EQ(r.TypedByte(), -1);
  EXPECT_EQ(r.TypedUByte(), 200);
  EXPECT_EQ(r.Compound(), 3);
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.at_end());
}

TEST(ReaderTest, OverrunFailsWithoutReadingPastTheEnd) {
  const Bytes b{0, 0, 1};
  Reader r(b);
  EXPECT_EQ(r.Int(), 0);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.UByte(), 0);  // stays failed
  EXPECT_FALSE(r.ok());
}

TEST(ReaderTest, RejectsNegativeAndOversizedStringLengths) {
  {
    Writer w;
    w.Int(-1);
    Reader r(w.bytes());
    r.String();
    EXPECT_FALSE(r.ok());
  }
  {
    Writer w;
    w.Int(100);
    w.UByte('a');
    Reader r(w.bytes());
    r.String();
    EXPECT_FALSE(r.ok());
  }
  {
    Writer w;
    w.Int(0x7fffffff);  // a list count that cannot fit the data
    Reader r(w.bytes());
    EXPECT_TRUE(r.StringList().empty());
    EXPECT_FALSE(r.ok());
  }
}

// Strings and lists up to the limits are read; one item more fails and says which limit.
TEST(ReaderTest, EnforcesStringAndListLimits) {
  const ReadLimits limits{8, 3};
  Writer w;
  w.String("12345678");
  w.StringList({"a", "b", "c"});
  w.UByte(libsumo::TYPE_COMPOUND);
  w.Int(3);
  Reader ok(w.bytes(), limits);
  EXPECT_EQ(ok.String(), "12345678");
  EXPECT_EQ(ok.StringList().size(), 3u);
  EXPECT_EQ(ok.Compound(), 3);
  EXPECT_TRUE(ok.ok() && ok.at_end());
  EXPECT_TRUE(ok.limit_error().empty());

  Writer s;
  s.TypedString("123456789");
  Reader long_string(s.bytes(), limits);
  EXPECT_EQ(long_string.TypedString(), "");
  EXPECT_FALSE(long_string.ok());
  EXPECT_EQ(long_string.limit_error(), "a string of 9 bytes is over the server's limit of 8 bytes");

  Writer l;
  l.StringList({"a", "b", "c", "d"});
  Reader long_list(l.bytes(), limits);
  EXPECT_TRUE(long_list.StringList().empty());
  EXPECT_EQ(long_list.limit_error(), "a list of 4 items is over the server's limit of 3 items");

  Writer c;
  c.UByte(libsumo::TYPE_COMPOUND);
  c.Int(1000000);
  Reader big_compound(c.bytes(), limits);
  EXPECT_EQ(big_compound.Compound(), 0);
  EXPECT_FALSE(big_compound.ok());
  EXPECT_EQ(big_compound.limit_error(),
            "a compound of 1000000 items is over the server's limit of 3 items");
}

TEST(ReaderTest, TypedReadsRejectWrongTypeIds) {
  Writer w;
  w.TypedDouble(1.0);
  Reader r(w.bytes());
  r.TypedInt();
  EXPECT_FALSE(r.ok());
}

TEST(ReaderTest, NegativeCompoundCountFails) {
  Writer w;
  w.UByte(libsumo::TYPE_COMPOUND);
  w.Int(-4);
  Reader r(w.bytes());
  r.Compound();
  EXPECT_FALSE(r.ok());
}

TEST(ReaderTest, SkipRespectsBounds) {
  const Bytes b{1, 2, 3};
  Reader r(b);
  r.Skip(2);
  EXPECT_EQ(r.UByte(), 3);
  r.Skip(1);
  EXPECT_FALSE(r.ok());
}

}  // namespace
}  // namespace utm::traci
