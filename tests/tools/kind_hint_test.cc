#include "tools/kind_hint.h"

#include <gtest/gtest.h>

#include <string>

namespace utm::tools {
namespace {

using scenario::FileKind;

TEST(KindHint, EveryKindNamesTheCommandsThatTakeIt) {
  EXPECT_NE(commandsFor(FileKind::kThreeAgent).find("`utm run`"), std::string_view::npos);
  EXPECT_NE(commandsFor(FileKind::kCorridor).find("`utm sweep`"), std::string_view::npos);
  EXPECT_NE(commandsFor(FileKind::kCosim).find("`utm cosim`"), std::string_view::npos);
}

TEST(KindHint, AFileOfAnotherKindGetsTheCommandToUse) {
  try {
    scenario::requireFileKind("name: \"c\"\ndemand { }\n", "c.pbtxt", FileKind::kThreeAgent);
    ADD_FAILURE() << "no FileKindError";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(loadErrorMessage(e),
              "c.pbtxt:2:1: error: demand: a field of a corridor scenario, so this file is a "
              "corridor scenario, not a three-agent scenario; use `utm serve`, `utm cosim`, "
              "`utm sweep` (or `utm regress` on its folder) for a corridor scenario");
  }
}

TEST(KindHint, OtherErrorsAreLeftAsTheyAre) {
  const scenario::ScenarioError e("f.pbtxt", 3, 4, "simulation.dt_s", "simulation.dt_s = 0: x");
  EXPECT_EQ(loadErrorMessage(e), e.what());
}

}  // namespace
}  // namespace utm::tools
