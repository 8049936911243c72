#include "utm/fcd_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tests/utm/test_worlds.h"

namespace utm {
namespace {

using testing::adversaryAgent;
using testing::straightRouteAgent;
using testing::worldWith;

const char* kHeader =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<fcd-export xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
    "xsi:noNamespaceSchemaLocation=\"http://sumo.dlr.de/xsd/fcd_file.xsd\">\n";

// Two drones: Hero "h" at (1, 2, 3) heading north, moving (3, 4, 0) m/s, 1.25 m flown;
// Adversary "a" at (-1.5, 0.25, 10) heading east, at rest.
struct Tiny {
  World world;
  SimState state;
};

Tiny tiny(const std::string& hero_id = "h") {
  Tiny t;
  t.world = worldWith({straightRouteAgent(hero_id, Role::kHero, Vec3(0, 0, 0), Vec3(20, 20, 0)),
                       adversaryAgent("a", Vec3(20, 0, 10))});
  t.state = resetState(t.world, 1);
  t.state.pos[0] = Vec3(1, 2, 3);
  t.state.vel[0] = Vec3(3, 4, 0);
  t.state.heading[0] = Vec3(0, 1, 0);
  t.state.flown[0] = 1.25;
  t.state.pos[1] = Vec3(-1.5, 0.25, 10);
  t.state.heading[1] = Vec3(1, 0, 0);
  return t;
}

const char* kHeroLine =
    "        <vehicle id=\"h\" x=\"1.000\" y=\"2.000\" z=\"3.000\" angle=\"0.00\" type=\"hero\" "
    "speed=\"5.000\" pos=\"1.250\"/>\n";
const char* kAdvLine =
    "        <vehicle id=\"a\" x=\"-1.500\" y=\"0.250\" z=\"10.000\" angle=\"90.00\" "
    "type=\"adversary\" speed=\"0.000\" pos=\"0.000\"/>\n";

TEST(FcdWriterTest, SumoAngleConvention) {
  EXPECT_DOUBLE_EQ(sumoAngle(Vec3(0, 1, 0)), 0.0);     // north
  EXPECT_DOUBLE_EQ(sumoAngle(Vec3(1, 0, 0)), 90.0);    // east
  EXPECT_DOUBLE_EQ(sumoAngle(Vec3(0, -1, 0)), 180.0);  // south
  EXPECT_DOUBLE_EQ(sumoAngle(Vec3(-1, 0, 0)), 270.0);  // west
  EXPECT_NEAR(sumoAngle(Vec3(1, 1, 0)), 45.0, 1e-12);
  EXPECT_NEAR(sumoAngle(Vec3(-1, 1, 0)), 315.0, 1e-12);
  EXPECT_NEAR(sumoAngle(Vec3(0.6, -0.8, 0)), 180.0 - 36.86989764584402, 1e-9);
  for (double a = -720; a <= 720; a += 7.5) {
    const double r = a * 3.14159265358979323846 / 180.0;
    const double s = sumoAngle(Vec3(std::sin(r), std::cos(r), 0));
    EXPECT_GE(s, 0.0);
    EXPECT_LT(s, 360.0);
  }
}

TEST(FcdWriterTest, RoleNames) {
  EXPECT_STREQ(roleName(Role::kHero), "hero");
  EXPECT_STREQ(roleName(Role::kFriend), "friend");
  EXPECT_STREQ(roleName(Role::kAdversary), "adversary");
}

TEST(FcdWriterTest, ExactXmlForATinyState) {
  Tiny t = tiny();
  std::ostringstream out;
  {
    FcdWriter w(out);
    w.writeStep(t.world, t.state, 0.1);
  }  // the destructor writes the footer
  const std::string want = std::string(kHeader) + "    <timestep time=\"0.10\">\n" + kHeroLine +
                           kAdvLine + "    </timestep>\n</fcd-export>\n";
  EXPECT_EQ(out.str(), want);
}

TEST(FcdWriterTest, CloseWritesTheFooterOnce) {
  Tiny t = tiny();
  std::ostringstream out;
  FcdWriter w(out);
  w.close();
  w.close();
  w.writeStep(t.world, t.state, 0.2);  // ignored after close
  EXPECT_EQ(out.str(), std::string(kHeader) + "</fcd-export>\n");
}

TEST(FcdWriterTest, SuffixAndExtraAttributes) {
  Tiny t = tiny();
  std::ostringstream out;
  FcdWriter w(out);
  const std::vector<std::string> extra = {" xai_top1=\"adv_ttc\"", ""};
  w.writeStep(t.world, t.state, 12.345, "_e3", &extra);
  w.close();
  const std::string s = out.str();
  EXPECT_NE(s.find("<timestep time=\"12.35\">"), std::string::npos) << s;
  EXPECT_NE(s.find("<vehicle id=\"h_e3\" x=\"1.000\""), std::string::npos) << s;
  EXPECT_NE(s.find("pos=\"1.250\" xai_top1=\"adv_ttc\"/>\n"), std::string::npos) << s;
  EXPECT_NE(s.find("<vehicle id=\"a_e3\""), std::string::npos) << s;
  EXPECT_NE(s.find("pos=\"0.000\"/>\n"), std::string::npos) << s;
}

TEST(FcdWriterTest, EndedDronesAreWrittenOnceMore) {
  Tiny t = tiny();
  std::ostringstream out;
  FcdWriter w(out);
  w.writeStep(t.world, t.state, 0.0);
  t.state.status[1] = AgentStatus::kCrashed;  // crashed during the next step
  w.writeStep(t.world, t.state, 0.1);         // its final position is recorded
  w.writeStep(t.world, t.state, 0.2);         // then it is gone
  w.close();
  const std::string want = std::string(kHeader) + "    <timestep time=\"0.00\">\n" + kHeroLine +
                           kAdvLine + "    </timestep>\n" + "    <timestep time=\"0.10\">\n" +
                           kHeroLine + kAdvLine + "    </timestep>\n" +
                           "    <timestep time=\"0.20\">\n" + kHeroLine + "    </timestep>\n" +
                           "</fcd-export>\n";
  EXPECT_EQ(out.str(), want);
}

TEST(FcdWriterTest, ByteIdenticalAcrossTwoWrites) {
  auto write = [] {
    Tiny t = tiny();
    std::ostringstream out;
    FcdWriter w(out);
    for (int k = 0; k < 20; ++k) {
      t.state.pos[0] += Vec3(0.1234567, -0.0000004, 0.5);
      t.state.flown[0] += 0.75;
      w.writeStep(t.world, t.state, 0.1 * k);
    }
    w.close();
    return out.str();
  };
  const std::string a = write(), b = write();
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 2000u);
}

// BUG (utm/fcd_writer.cc, FcdWriter::writeStep): vehicle ids are written verbatim into the
// id="..." attribute. The loader accepts any clean UTF-8 id (scenarios/loader.cc checkId), so an
// id such as `r&d "1" <x>` yields malformed XML that SUMO's tools cannot read. The id must be
// XML-escaped (& -> &amp;, " -> &quot;, < -> &lt;, > -> &gt;, ' -> &apos;).
TEST(FcdWriterTest, VehicleIdsAreXmlEscaped) {
  Tiny t = tiny("r&d \"1\" <x>");
  std::ostringstream out;
  FcdWriter w(out);
  w.writeStep(t.world, t.state, 0.0);
  w.close();
  EXPECT_NE(out.str().find("id=\"r&amp;d &quot;1&quot; &lt;x&gt;\""), std::string::npos)
      << out.str();
}

TEST(FcdWriterTest, TimePrecisionFollowsTheStepLength) {
  EXPECT_EQ(timeDecimals(0.1), 2);
  EXPECT_EQ(timeDecimals(0.25), 2);
  EXPECT_EQ(timeDecimals(1.0), 2);
  EXPECT_EQ(timeDecimals(0.004), 3);
  EXPECT_EQ(timeDecimals(0.0125), 4);
  EXPECT_EQ(timeDecimals(1.0 / 3.0), 6);
}

TEST(FcdWriterTest, XmlEscapeReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(xmlEscape("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e&apos;f");
  EXPECT_EQ(xmlEscape("hero_e3"), "hero_e3");
}

}  // namespace
}  // namespace utm
