#include "xai/data_attribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace utm::xai {
namespace {

Decision decision(std::vector<float> obs) {
  Decision d;
  d.obs = std::move(obs);
  return d;
}

TEST(DataAttributionTest, IsTheAbsoluteStandardisedDeviation) {
  // Feature 0: {1, 3} mean 2, sample std sqrt(2); feature 1 constant.
  const std::vector<Decision> ds{decision({1.0f, 5.0f}), decision({3.0f, 5.0f})};
  const AttributionMatrix a = dataDeviationAttribution(ds, 2);
  ASSERT_EQ(a.rows, 2);
  ASSERT_EQ(a.cols, 2);
  EXPECT_DOUBLE_EQ(a.row(0)[0], 1.0 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(a.row(1)[0], 1.0 / std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(a.row(0)[1], 0.0);
  EXPECT_DOUBLE_EQ(a.row(1)[1], 0.0);
}

TEST(DataAttributionTest, RejectsMisSizedObservations) {
  const std::vector<Decision> ds{decision({1.0f, 2.0f}), decision({1.0f})};
  EXPECT_THROW(dataDeviationAttribution(ds, 2), std::invalid_argument);
  EXPECT_THROW(dataDeviationAttribution(ds, 0), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
