#include "rl/spaces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace rl {
namespace {

TEST(Discrete_Unit, ContainsExactlyItsRange) {
  const Discrete space(4, /*start=*/2);
  EXPECT_FALSE(space.contains(1));
  EXPECT_TRUE(space.contains(2));
  EXPECT_TRUE(space.contains(5));
  EXPECT_FALSE(space.contains(6));
}

TEST(Discrete_Unit, SamplesEveryValueAboutEquallyOften) {
  const Discrete space(4);
  Rng rng(1);
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 40000; ++i) {
    const int value = space.sample(rng);
    ASSERT_TRUE(space.contains(value));
    ++counts[value];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Discrete_Unit, RejectsNonPositiveSize) {
  EXPECT_THROW(Discrete(0), std::invalid_argument);
  EXPECT_THROW(Discrete(-3), std::invalid_argument);
}

TEST(Box_Unit, ContainsChecksSizeBoundsAndNan) {
  const Box box(Eigen::Vector2f(-1, 0), Eigen::Vector2f(1, 2));
  EXPECT_TRUE(box.contains(Eigen::Vector2f(0, 2)));
  EXPECT_FALSE(box.contains(Eigen::Vector2f(0, 2.01f)));
  EXPECT_FALSE(box.contains(Eigen::Vector3f(0, 0, 0)));
  EXPECT_FALSE(box.contains(Eigen::Vector2f(std::nanf(""), 1)));
}

TEST(Box_Unit, SamplesStayInsideBoundedAndHalfBoundedDimensions) {
  const float inf = std::numeric_limits<float>::infinity();
  const Box box(Eigen::Vector3f(-1, 0, -inf), Eigen::Vector3f(1, inf, inf));
  Rng rng(2);
  double mean_bounded = 0;
  for (int i = 0; i < 10000; ++i) {
    const auto x = box.sample(rng);
    ASSERT_TRUE(box.contains(x));
    ASSERT_GE(x[1], 0.0f);
    mean_bounded += x[0] / 10000.0;
  }
  EXPECT_NEAR(mean_bounded, 0.0, 0.05);
}

TEST(Box_Unit, RejectsInvertedOrMismatchedBounds) {
  EXPECT_THROW(Box(Eigen::Vector2f(1, 0), Eigen::Vector2f(0, 1)), std::invalid_argument);
  EXPECT_THROW(Box(Eigen::Vector2f(0, 0), Eigen::Vector3f(1, 1, 1)), std::invalid_argument);
}

TEST(Spaces_Unit, DescribeAndJson) {
  EXPECT_EQ(describe(Space(Discrete(16))), "Discrete(16)");
  const auto json = to_json(Space(Box(2, -1.0f, std::numeric_limits<float>::infinity())));
  EXPECT_EQ(json["type"], "Box");
  EXPECT_EQ(json["shape"][0], 2);
  EXPECT_TRUE(json["high"][0].is_null());
  EXPECT_EQ(discrete_size(Space(Discrete(5)), "x"), 5);
  EXPECT_THROW(discrete_size(Space(Box(1, 0, 1)), "observations"), std::invalid_argument);
}

}  // namespace
}  // namespace rl
