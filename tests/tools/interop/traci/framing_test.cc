#include "tools/interop/traci/framing.h"

#include <gtest/gtest.h>
#include <libsumo/TraCIConstants.h>

#include <string>
#include <vector>

namespace utm::traci {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(AppendCommandTest, ShortFormUpTo255Bytes) {
  Writer w;
  const Bytes content(253, 7);
  AppendCommand(w, 0x42, content);
  ASSERT_EQ(w.size(), 255u);
  EXPECT_EQ(w.bytes()[0], 255);
  EXPECT_EQ(w.bytes()[1], 0x42);
}

TEST(AppendCommandTest, LongFormAbove255Bytes) {
  Writer w;
  const Bytes content(254, 7);
  AppendCommand(w, 0x42, content);
  ASSERT_EQ(w.size(), 260u);
  Reader r(w.bytes());
  EXPECT_EQ(r.UByte(), 0);
  EXPECT_EQ(r.Int(), 260);  // counts the zero byte and itself, like Python traci
  EXPECT_EQ(r.UByte(), 0x42);
}

TEST(AppendStatusTest, ShortFormWithCorrectLength) {
  Writer w;
  AppendStatus(w, 0xa4, libsumo::RTYPE_ERR, "boom");
  EXPECT_EQ(w.bytes(), (Bytes{11, 0xa4, 0xff, 0, 0, 0, 4, 'b', 'o', 'o', 'm'}));
}

TEST(AppendStatusTest, LongDescriptionsAreCutToStayShort) {
  Writer w;
  AppendStatus(w, 1, libsumo::RTYPE_ERR, std::string(1000, 'x'));
  EXPECT_EQ(w.size(), 255u);
  EXPECT_EQ(w.bytes()[0], 255);
}

TEST(FrameMessageTest, PrefixesTotalLength) {
  const Bytes body{1, 2, 3};
  EXPECT_EQ(FrameMessage(body), (Bytes{0, 0, 0, 7, 1, 2, 3}));
}

TEST(CommandCursorTest, WalksShortAndLongCommands) {
  Writer body;
  AppendCommand(body, 0x02, Bytes(8, 0));
  AppendCommand(body, 0xa4, Bytes(300, 1));
  AppendCommand(body, 0x7f, {});
  CommandCursor cursor(body.bytes());
  CommandView cmd;
  ASSERT_EQ(cursor.Next(&cmd), CommandCursor::Result::kCommand);
  EXPECT_EQ(cmd.id, 0x02);
  EXPECT_EQ(cmd.content.size(), 8u);
  ASSERT_EQ(cursor.Next(&cmd), CommandCursor::Result::kCommand);
  EXPECT_EQ(cmd.id, 0xa4);
  EXPECT_EQ(cmd.content.size(), 300u);
  EXPECT_EQ(cmd.content[299], 1);
  ASSERT_EQ(cursor.Next(&cmd), CommandCursor::Result::kCommand);
  EXPECT_EQ(cmd.id, 0x7f);
  EXPECT_TRUE(cmd.content.empty());
  EXPECT_EQ(cursor.Next(&cmd), CommandCursor::Result::kEnd);
}

TEST(CommandCursorTest, AcceptsLongFormEvenForSmallCommands) {
  const Bytes body{0, 0, 0, 0, 7, 0x00, 9};
  CommandCursor cursor(body);
  CommandView cmd;
  ASSERT_EQ(cursor.Next(&cmd), CommandCursor::Result::kCommand);
  EXPECT_EQ(cmd.id, 0);
  EXPECT_EQ(cmd.content.size(), 1u);
}

struct MalformedCase {
  const char* name;
  Bytes body;
  int id;  // expected malformed_id
};

class CommandCursorMalformedTest : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(CommandCursorMalformedTest, ReportsMalformedAndStays) {
  CommandCursor cursor(GetParam().body);
  CommandView cmd;
  EXPECT_EQ(cursor.Next(&cmd), CommandCursor::Result::kMalformed);
  EXPECT_EQ(cursor.malformed_id(), GetParam().id);
  EXPECT_EQ(cursor.Next(&cmd), CommandCursor::Result::kMalformed);
}

INSTANTIATE_TEST_SUITE_P(
    Framing, CommandCursorMalformedTest,
    ::testing::Values(MalformedCase{"length_one", {1, 0x02}, 0x02},
                      MalformedCase{"past_end", {10, 0xa4, 1, 2}, 0xa4},
                      MalformedCase{"only_length", {5}, 0},
                      MalformedCase{"long_too_small", {0, 0, 0, 0, 5, 0xab}, 0xab},
                      MalformedCase{"long_negative", {0, 0xff, 0xff, 0xff, 0xff, 0xab}, 0xab},
                      MalformedCase{"long_past_end", {0, 0, 0, 1, 0, 0xab, 0}, 0xab},
                      MalformedCase{"long_truncated_header", {0, 0, 0}, 0}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CommandCursorTest, MalformedAfterAGoodCommand) {
  Writer body;
  AppendCommand(body, 0x00, {});
  body.UByte(200);  // claims 200 bytes, only 2 follow
  body.UByte(0x02);
  CommandCursor cursor(body.bytes());
  CommandView cmd;
  EXPECT_EQ(cursor.Next(&cmd), CommandCursor::Result::kCommand);
  EXPECT_EQ(cursor.Next(&cmd), CommandCursor::Result::kMalformed);
  EXPECT_EQ(cursor.malformed_id(), 0x02);
}

TEST(MessageAssemblerTest, ReassemblesByteByByte) {
  const Bytes msg = FrameMessage(Bytes{0x02, 0x00});
  MessageAssembler a(1024);
  Bytes body;
  for (std::size_t i = 0; i < msg.size(); ++i) {
    EXPECT_EQ(a.Next(&body), MessageAssembler::Result::kNeedMore);
    a.Feed(std::span(msg).subspan(i, 1));
    EXPECT_TRUE(a.partial());
    EXPECT_EQ(a.first_complete(), i + 1 == msg.size());
  }
  ASSERT_EQ(a.Next(&body), MessageAssembler::Result::kMessage);
  EXPECT_EQ(body, (Bytes{0x02, 0x00}));
  EXPECT_FALSE(a.partial());
}

TEST(MessageAssemblerTest, SplitsSeveralMessagesFromOneFeed) {
  Bytes stream = FrameMessage(Bytes{1});
  const Bytes second = FrameMessage(Bytes{});
  const Bytes third = FrameMessage(Bytes{2, 3});
  stream.insert(stream.end(), second.begin(), second.end());
  stream.insert(stream.end(), third.begin(), third.end());
  stream.push_back(0);  // start of a fourth message
  MessageAssembler a(1024);
  a.Feed(stream);
  Bytes body;
  ASSERT_EQ(a.Next(&body), MessageAssembler::Result::kMessage);
  EXPECT_EQ(body, Bytes{1});
  ASSERT_EQ(a.Next(&body), MessageAssembler::Result::kMessage);
  EXPECT_TRUE(body.empty());
  ASSERT_EQ(a.Next(&body), MessageAssembler::Result::kMessage);
  EXPECT_EQ(body, (Bytes{2, 3}));
  EXPECT_EQ(a.Next(&body), MessageAssembler::Result::kNeedMore);
  EXPECT_EQ(a.buffered(), 1u);
}

TEST(MessageAssemblerTest, RejectsLengthsBelowFour) {
  for (const Bytes& head : {Bytes{0, 0, 0, 3}, Bytes{0, 0, 0, 0}, Bytes{0xff, 0xff, 0xff, 0xff}}) {
    MessageAssembler a(1024);
    a.Feed(head);
    Bytes body;
    EXPECT_TRUE(a.first_complete());
    EXPECT_EQ(a.Next(&body), MessageAssembler::Result::kBadLength);
  }
}

// A message over the limit is reported once its first command id is known, then skipped byte by
// byte as it arrives (nothing buffered), and the stream goes on with the next message.
TEST(MessageAssemblerTest, SkipsATooLongMessageAndGoesOn) {
  for (const bool long_form : {false, true}) {
    Writer body;
    const Bytes big(long_form ? 600 : 200, 7);
    AppendCommand(body, 0xa4, big);
    Bytes stream = FrameMessage(body.bytes());
    const std::size_t too_long = stream.size();
    const Bytes next = FrameMessage(Bytes{2, 0});
    stream.insert(stream.end(), next.begin(), next.end());
    MessageAssembler a(100);
    Bytes out;
    int reported = 0;
    int messages = 0;
    for (std::size_t i = 0; i < stream.size(); ++i) {
      a.Feed(std::span(stream).subspan(i, 1));
      EXPECT_LE(a.buffered(), 10u);
      const MessageAssembler::Result r = a.Next(&out);
      if (r == MessageAssembler::Result::kTooLong) {
        ++reported;
        EXPECT_EQ(i, 9u);  // the 10th byte holds the id in both forms
        EXPECT_EQ(a.too_long().length, too_long);
        EXPECT_EQ(a.too_long().first_id, 0xa4);
      } else if (r == MessageAssembler::Result::kMessage) {
        ++messages;
        EXPECT_EQ(out, (Bytes{2, 0}));
      } else {
        ASSERT_EQ(r, MessageAssembler::Result::kNeedMore);
      }
      EXPECT_EQ(a.partial(), i + 1 != too_long && i + 1 != stream.size()) << i;
    }
    EXPECT_EQ(reported, 1);
    EXPECT_EQ(messages, 1);
  }
}

TEST(MessageAssemblerTest, CompactsLongStreams) {
  MessageAssembler a(1 << 20);
  const Bytes msg = FrameMessage(Bytes(1000, 5));
  Bytes body;
  for (int i = 0; i < 100; ++i) {
    a.Feed(msg);
    a.Feed(std::span(msg).subspan(0, 10));
    ASSERT_EQ(a.Next(&body), MessageAssembler::Result::kMessage);
    a.Feed(std::span(msg).subspan(10));
    ASSERT_EQ(a.Next(&body), MessageAssembler::Result::kMessage);
    EXPECT_EQ(body.size(), 1000u);
  }
  EXPECT_EQ(a.buffered(), 0u);
}

}  // namespace
}  // namespace utm::traci
