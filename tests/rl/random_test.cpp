#include "rl/random.hpp"

#include <gtest/gtest.h>

#include <set>

namespace rl {
namespace {

TEST(DeriveSeed_Unit, IsAFunctionOfSeedAndStream) {
  EXPECT_EQ(derive_seed(42, "env"), derive_seed(42, "env"));
  EXPECT_NE(derive_seed(42, "env"), derive_seed(42, "agent"));
  EXPECT_NE(derive_seed(42, "env"), derive_seed(43, "env"));
}

TEST(UniformInt_Unit, CoversRangeWithoutBias) {
  Rng rng(3);
  std::vector<int> counts(3, 0);
  for (int i = 0; i < 30000; ++i) {
    const int v = uniform_int(rng, 3);
    ASSERT_GE(v, 0);
    ASSERT_LT(v, 3);
    ++counts[v];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  EXPECT_THROW(uniform_int(rng, 0), std::invalid_argument);
}

TEST(Uniform01_Unit, StaysInHalfOpenInterval) {
  Rng rng(4);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
}

TEST(StandardNormal_Unit, HasUnitVariance) {
  Rng rng(5);
  double sum = 0, squares = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = standard_normal(rng);
    sum += x;
    squares += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(squares / n, 1.0, 0.02);
}

}  // namespace
}  // namespace rl
