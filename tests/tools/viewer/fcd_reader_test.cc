#include "tools/viewer/fcd_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace utm::viewer {
namespace {

constexpr const char* kFcd = R"(<?xml version="1.0" encoding="UTF-8"?>
<fcd-export>
    <timestep time="0.00">
        <vehicle id="b" x="1.000" y="2.000" z="3.000" angle="0" type="friend" speed="7.5"/>
        <vehicle id="a&amp;1" x="4.000" y="5.000" type="hero" xai_action="strafe-left" xai_top1="cl_left" xai_top2="adv_ttc" xai_top3="cl_left"/>
    </timestep>
    <!-- a comment <vehicle id="ignored" x="0" y="0"/> -->
    <timestep time="0.10">
        <vehicle id="a&amp;1" x="4.500" y="5.000" z="1.000" type="hero"/>
    </timestep>
</fcd-export>
)";

// Expects parseFcd(text) to throw a ViewInputError whose message is `expected`.
void expectError(const std::string& text, const std::string& expected) {
  try {
    parseFcd(text, "f.xml");
    FAIL() << "no error, expected " << expected;
  } catch (const ViewInputError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

TEST(FcdReader, ReadsDronesFramesAndDecisions) {
  const Replay r = parseFcd(kFcd, "runs/x.fcd.xml");
  EXPECT_EQ(r.title, "x.fcd.xml");
  ASSERT_EQ(r.drones.size(), 2u);
  EXPECT_EQ(r.drones[0].id, "b");
  EXPECT_EQ(r.drones[0].kind, "friend");
  EXPECT_EQ(r.drones[1].id, "a&1");
  EXPECT_EQ(r.drones[1].kind, "hero");
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(r.frames[1].time, 0.1);
  ASSERT_EQ(r.frames[0].drone, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.frames[0].pos[0], Vec3(1, 2, 3));
  EXPECT_EQ(r.frames[0].pos[1], Vec3(4, 5, 0));  // z defaults to 0
  ASSERT_EQ(r.frames[1].drone, (std::vector<int>{1}));
  EXPECT_EQ(r.frames[1].pos[0], Vec3(4.5, 5, 1));
  ASSERT_EQ(r.frames[0].decisions.size(), 1u);
  const ReplayDecision& d = r.frames[0].decisions[0];
  EXPECT_EQ(d.drone, 1);
  EXPECT_EQ(r.explain_actions.at(d.action), "strafe-left");
  ASSERT_EQ(d.features.size(), 3u);
  EXPECT_EQ(r.explain_features.at(d.features[0]), "cl_left");
  EXPECT_EQ(r.explain_features.at(d.features[1]), "adv_ttc");
  EXPECT_EQ(d.features[2], d.features[0]);  // names are interned
  EXPECT_TRUE(r.frames[1].decisions.empty());
}

TEST(FcdReader, FramesListDronesInAscendingOrder) {
  const Replay r = parseFcd(
      "<fcd-export><timestep time=\"0\"><vehicle id=\"a\" x=\"0\" y=\"0\"/></timestep>"
      "<timestep time=\"1\"><vehicle id=\"b\" x=\"1\" y=\"0\"/><vehicle id=\"a\" x=\"2\" "
      "y=\"0\"/></timestep></fcd-export>",
      "f.xml");
  ASSERT_EQ(r.frames[1].drone, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.frames[1].pos[0].x(), 2.0);
  EXPECT_EQ(r.frames[1].pos[1].x(), 1.0);
}

TEST(FcdReader, BadInputIsLocated) {
  expectError("<routes/>\n", "f.xml:1:1: error: not an FCD file: no <fcd-export> element");
  expectError("<fcd-export>\n</fcd-export>\n", "f.xml: error: the FCD file has no <timestep>");
  expectError("<fcd-export>\n  <vehicle id=\"a\" x=\"0\" y=\"0\"/>\n",
              "f.xml:2:3: error: <vehicle> outside a <timestep>");
  expectError("<fcd-export><timestep time=\"0\">\n <vehicle id=\"a\" x=\"nan\" y=\"0\"/>",
              "f.xml:2:21: error: x=\"nan\": not a finite number");
  expectError("<fcd-export><timestep time=\"0\">\n <vehicle id=\"a\" y=\"0\"/>",
              "f.xml:2:2: error: <vehicle> without the 'x' attribute");
  expectError("<fcd-export><timestep time=\"1\"></timestep>\n<timestep time=\"1\">",
              "f.xml:2:17: error: timestep time 1 does not increase (previous 1)");
  expectError(
      "<fcd-export><timestep time=\"0\"><vehicle id=\"a\" x=\"0\" y=\"0\"/>\n<vehicle id=\"a\" "
      "x=\"0\" y=\"0\"/>",
      "f.xml:2:14: error: vehicle 'a' twice in one timestep");
  expectError("<fcd-export><timestep time=\"0\"><vehicle id=\"a\" x=\"0",
              "f.xml:1:50: error: attribute 'x': unterminated value");
  expectError("<fcd-export><!-- open", "f.xml:1:13: error: unterminated comment");
}

TEST(FcdReader, MissingFileAndFolderAreErrors) {
  EXPECT_THROW(readFcd("/nonexistent/run.fcd.xml"), ViewInputError);
  EXPECT_THROW(readFcd("/tmp"), ViewInputError);
}

}  // namespace
}  // namespace utm::viewer
