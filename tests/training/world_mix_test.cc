#include "training/world_mix.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "scenarios/loader.h"
#include "scenarios/world_builder.h"

namespace utm::training {
namespace {

const std::string kStock = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/";

// A main sampler that hands out one marker World.
WorldSampler marker(std::shared_ptr<const World>& out) {
  const scenario::Scenario s = scenario::loadScenario(kStock + "phase1.pbtxt");
  out = std::make_shared<const World>(scenario::buildWorld(s, kStock + "phase1.pbtxt"));
  return [w = out](std::uint64_t) { return w; };
}

TEST(WorldMixTest, FractionOfEpisodesFlyEachFixedFileDeterministically) {
  std::shared_ptr<const World> main_world;
  const WorldSampler mix = mixedSampler({kStock + "scenario1.pbtxt", kStock + "scenario2.pbtxt"},
                                        0.25, marker(main_world));
  int main_n = 0, s1 = 0, s2 = 0;
  constexpr int kEpisodes = 4000;
  for (std::uint64_t seed = 0; seed < kEpisodes; ++seed) {
    const auto w = mix(seed);
    EXPECT_EQ(w, mix(seed));  // the same seed, the same World
    if (w == main_world) {
      ++main_n;
    } else if (w->name == "scenario1") {
      ++s1;
    } else {
      ASSERT_EQ(w->name, "scenario2");
      ++s2;
    }
  }
  // 12.5 % each: 500 expected, binomial sd about 21.
  EXPECT_NEAR(s1, 500, 80);
  EXPECT_NEAR(s2, 500, 80);
  EXPECT_EQ(main_n + s1 + s2, kEpisodes);
}

TEST(WorldMixTest, ZeroAndOneAndBadArguments) {
  std::shared_ptr<const World> main_world;
  const WorldSampler main = marker(main_world);
  const std::vector<std::string> files = {kStock + "scenario1.pbtxt"};
  const WorldSampler never = mixedSampler(files, 0.0, main);
  const WorldSampler always = mixedSampler(files, 1.0, main);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    EXPECT_EQ(never(seed), main_world);
    EXPECT_EQ(always(seed)->name, "scenario1");
  }
  EXPECT_THROW(mixedSampler(files, 1.5, main), std::invalid_argument);
  EXPECT_THROW(mixedSampler(std::vector<std::string>{}, 0.5, main), std::invalid_argument);
  EXPECT_THROW(mixedSampler(files, 0.5, WorldSampler{}), std::invalid_argument);
  EXPECT_THROW(mixedSampler({kStock + "robust.pbtxt"}, 0.5, main), std::invalid_argument);
}

}  // namespace
}  // namespace utm::training
