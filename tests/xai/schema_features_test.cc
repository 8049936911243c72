#include "xai/schema_features.h"

#include <gtest/gtest.h>

namespace utm::xai {
namespace {

TEST(SchemaFeaturesTest, KeepsNamesGroupsAndOrder) {
  const std::vector<utm::Feature> schema{{"own_x", "own", "m", -10, 30},
                                         {"adv_ttc", "adversary", "s", 0, 60},
                                         {"cl_left", "clearance", "m", 0, 100}};
  const auto f = fromSchema(schema);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[1].name, "adv_ttc");
  EXPECT_EQ(f[1].group, "adversary");
  EXPECT_EQ(f[2].group, "clearance");
  EXPECT_NO_THROW(validateFeatures(f, 3));
}

}  // namespace
}  // namespace utm::xai
