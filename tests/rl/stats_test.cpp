#include "rl/stats.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rl
