#include "tools/experiments/markdown_text.h"

#include <gtest/gtest.h>

namespace utm::experiments {
namespace {

TEST(MarkdownCodeTest, FenceOutgrowsTheBackticksInside) {
  EXPECT_EQ(markdownCode("scenarios/c.pbtxt"), "`scenarios/c.pbtxt`");
  EXPECT_EQ(markdownCode("a`b"), "``a`b``");
  EXPECT_EQ(markdownCode("a``b`"), "``` a``b` ```");
  EXPECT_EQ(markdownCode("`"), "`` ` ``");
}

TEST(MarkdownCodeTest, TableBarsAndControlCharactersStayOnOneCellLine) {
  EXPECT_EQ(markdownCode("x|y"), "`x\\|y`");
  EXPECT_EQ(markdownCode("a\nb\tc\x01"), "`a\\nb\\tc\\x01`");
  EXPECT_EQ(markdownCode("<b>&amp;</b> *x*"), "`<b>&amp;</b> *x*`");
}

}  // namespace
}  // namespace utm::experiments
