#include "rl/stats.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rl {
namespace {

TEST(Stats_Unit, MovingMeanAveragesTheLastWindowAtEachIndex) {
  const std::vector<double> values{1, 2, 3, 4, 10};
  const std::vector<double> expected{1, 1.5, 2, 3, 17.0 / 3};
  const auto moving = moving_mean(values, 3);
  ASSERT_EQ(moving.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(moving[i], expected[i]) << i;
  EXPECT_DOUBLE_EQ(moving.back(), trailing_mean(values, 3));
  EXPECT_TRUE(moving_mean({}, 3).empty());
}

TEST(Stats_Unit, PercentileInterpolatesAsNumpy) {
  // numpy.percentile([4, 1, 3, 2], q) for q = 0, 25, 50, 90, 100.
  const std::vector<double> values{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(percentile(values, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(values, 25), 1.75);
  EXPECT_DOUBLE_EQ(percentile(values, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile(values, 90), 3.7);
  EXPECT_DOUBLE_EQ(percentile(values, 100), 4.0);
  EXPECT_DOUBLE_EQ(median({5, 1, 9}), 5.0);
  EXPECT_THROW(percentile({}, 50), std::invalid_argument);
  EXPECT_THROW(percentile(values, 101), std::invalid_argument);
}

}  // namespace
}  // namespace rl
