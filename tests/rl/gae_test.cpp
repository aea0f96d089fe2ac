#include "rl/gae.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace rl {
namespace {

// One env, four steps: steps 0-1 end an episode by truncation at step 1, steps
// 2-3 continue a new one that is terminated at step 3. gamma 0.9, lambda 0.5.
TEST(Gae_Unit, HandComputedExampleWithATruncationAndATermination) {
  const std::vector<float> rewards{1, 2, 3, 4};
  const std::vector<float> values{10, 20, 30, 40};
  // Step 1's next value is V(final observation) = 50, not the next episode's 30.
  const std::vector<float> next_values{20, 50, 40, 99};
  const std::vector<std::uint8_t> terminated{0, 0, 0, 1};
  const std::vector<std::uint8_t> truncated{0, 1, 0, 0};
  std::vector<float> advantages(4), returns(4);
  compute_gae({4, 1, rewards.data(), values.data(), next_values.data(), terminated.data(),
               truncated.data()},
              0.9, 0.5, advantages.data(), returns.data());
  // By hand:
  //   delta_3 = 4 + 0 - 40 = -36                  (terminated: no bootstrap) A_3 = -36
  //   delta_2 = 3 + 0.9 * 40 - 30 = 9             A_2 = 9 + 0.45 * -36 = -7.2
  //   delta_1 = 2 + 0.9 * 50 - 20 = 27            (truncated: bootstraps) A_1 = 27
  //   delta_0 = 1 + 0.9 * 20 - 10 = 9             A_0 = 9 + 0.45 * 27 = 21.15
  EXPECT_FLOAT_EQ(advantages[3], -36.0f);
  EXPECT_FLOAT_EQ(advantages[2], -7.2f);
  EXPECT_FLOAT_EQ(advantages[1], 27.0f);
  EXPECT_FLOAT_EQ(advantages[0], 21.15f);
  for (int t = 0; t < 4; ++t) EXPECT_FLOAT_EQ(returns[t], advantages[t] + values[t]);
}

TEST(Gae_Unit, EnvsAreIndependentAndLambdaOneGivesDiscountedReturns) {
  // Two envs step-major; env 1 never ends, so with lambda 1 its advantage plus
  // value is the discounted return bootstrapped from the last next value.
  const std::vector<float> rewards{1, 1, 1, 1, 1, 1};
  const std::vector<float> values{0, 5, 0, 5, 0, 5};
  const std::vector<float> next_values{0, 5, 0, 5, 0, 5};
  const std::vector<std::uint8_t> terminated{1, 0, 1, 0, 1, 0};
  const std::vector<std::uint8_t> truncated(6, 0);
  std::vector<float> advantages(6), returns(6);
  compute_gae({3, 2, rewards.data(), values.data(), next_values.data(), terminated.data(),
               truncated.data()},
              0.5, 1.0, advantages.data(), returns.data());
  for (int t = 0; t < 3; ++t) EXPECT_FLOAT_EQ(returns[t * 2], 1.0f) << "env 0 ends every step";
  EXPECT_FLOAT_EQ(returns[4 + 1], 1 + 0.5f * 5);
  EXPECT_FLOAT_EQ(returns[2 + 1], 1 + 0.5f * (1 + 0.5f * 5));
  EXPECT_FLOAT_EQ(returns[0 + 1], 1 + 0.5f * (1 + 0.5f * (1 + 0.5f * 5)));
}

TEST(Gae_Unit, RejectsBadParameters) {
  float x = 0;
  std::uint8_t f = 0;
  std::vector<float> out(1);
  EXPECT_THROW(compute_gae({1, 1, &x, &x, &x, &f, &f}, 1.5, 0.9, out.data(), out.data()),
               std::invalid_argument);
  EXPECT_THROW(compute_gae({1, 0, &x, &x, &x, &f, &f}, 0.9, 0.9, out.data(), out.data()),
               std::invalid_argument);
}

}  // namespace
}  // namespace rl
