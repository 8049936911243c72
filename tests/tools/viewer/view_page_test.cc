#include "tools/viewer/view_page.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace utm::viewer {
namespace {

Replay twoFrames() {
  Replay r;
  r.title = "t</script>";
  r.source = "s";
  r.drones = {{"a</script>", "hero"}, {"b", "interceptor"}};
  for (int k = 0; k < 5; ++k) {
    ReplayFrame f;
    f.time = 0.1 * k;
    f.drone = {0, 1};
    f.pos = {Vec3(k, 0.004, 10), Vec3(-k, 100, 10)};
    r.frames.push_back(f);
  }
  r.airspace = Aabb{Vec3(-10, -10, 0), Vec3(30, 30, 20)};
  Obstacle box;
  box.box = Aabb{Vec3(0, 0, 0), Vec3(1, 2, 3)};
  r.obstacles.push_back(box);
  return r;
}

TEST(ViewPage, JsonKeepsEveryStrideThFrameRoundedToCentimetres) {
  const Replay r = twoFrames();
  const nlohmann::json j = replayJson(r, detectReplayConflicts(r), 2);
  ASSERT_EQ(j["times"].size(), 3u);  // frames 0, 2, 4
  EXPECT_DOUBLE_EQ(j["times"][1].get<double>(), 0.2);
  EXPECT_EQ(j["frames"][1], nlohmann::json::array({0, 2.0, 0.0, 10.0, 1, -2.0, 100.0, 10.0}));
  EXPECT_NEAR(j["dt"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(j["drones"][1]["kind"], "interceptor");
  EXPECT_EQ(j["obstacles"][0]["box"][1], nlohmann::json::array({1.0, 2.0, 3.0}));
  EXPECT_EQ(j["explain"], nullptr);
  EXPECT_EQ(j["tube"], nullptr);
  EXPECT_EQ(j["counts"]["los"], 0);
}

TEST(ViewPage, PageEmbedsBundleAndDataWithoutEndingTheirScripts) {
  const Replay r = twoFrames();
  const std::string page =
      viewerPage(r, detectReplayConflicts(r), "var s = '</script>'; run();", 1);
  EXPECT_NE(page.find("<title>t&lt;/script&gt; - utm view</title>"), std::string::npos);
  EXPECT_NE(page.find("var s = '<\\/script>'; run();"), std::string::npos);
  EXPECT_NE(page.find("a<\\/script>"), std::string::npos);
  // Exactly the two script elements close.
  int closes = 0;
  for (std::size_t p = 0; (p = page.find("</script>", p)) != std::string::npos; ++p) ++closes;
  EXPECT_EQ(closes, 2);
  EXPECT_EQ(page.find("http"), std::string::npos);  // nothing to fetch
}

TEST(ViewPage, StrideBoundsThePositions) {
  Replay r;
  r.drones.resize(1000);
  r.frames.resize(1000);
  for (ReplayFrame& f : r.frames) f.drone.assign(1000, 0);
  EXPECT_EQ(autoStride(r), 3);  // 1e6 positions / 400,000
  r.frames.resize(10);
  EXPECT_EQ(autoStride(r), 1);
}

TEST(ViewPage, BundleFromTheEnvironment) {
  ::setenv("UTM_VIEWER_BUNDLE", "/nonexistent/viewer.js", 1);
  EXPECT_FALSE(locateViewerBundle().has_value());
  ::setenv("UTM_VIEWER_BUNDLE", UTM_TEST_DATA, 1);
  EXPECT_EQ(locateViewerBundle().value(), UTM_TEST_DATA);
  ::unsetenv("UTM_VIEWER_BUNDLE");
}

}  // namespace
}  // namespace utm::viewer
