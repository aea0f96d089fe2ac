// numpy's legacy RandomState, against numbers numpy 1.24 (Debian 12's
// python3-numpy) printed for the same seeds.
#include "rl/numpy/random_state.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rl::numpy {
namespace {

TEST(NumpyRandomState_Reference, RandomSampleMatchesNumpy) {
  // np.random.seed(42); [np.random.random_sample() for _ in range(3)]
  RandomState state(42);
  EXPECT_EQ(state.random_sample(), 0.3745401188473625);
  EXPECT_EQ(state.random_sample(), 0.9507143064099162);
  EXPECT_EQ(state.random_sample(), 0.7319939418114051);
}

TEST(NumpyRandomState_Reference, StandardNormalMatchesNumpyPairByPair) {
  // np.random.seed(42); [np.random.standard_normal() for _ in range(5)]
  RandomState state(42);
  for (double expected : {0.4967141530112327, -0.13826430117118466, 0.6476885381006925,
                          1.5230298564080254, -0.23415337472333597}) {
    EXPECT_EQ(state.standard_normal(), expected);
  }
  // np.random.seed(2**32 - 1); np.random.standard_normal()
  EXPECT_EQ(RandomState(4294967295ULL).standard_normal(), 0.6484086742306527);
}

TEST(NumpyRandomState_Reference, NormalIsLocPlusScaleTimesTheStandardDraw) {
  // np.random.seed(0); [np.random.normal(0.001, 0.02) for _ in range(3)]
  RandomState state(0);
  EXPECT_EQ(state.normal(0.001, 0.02), 0.036281046919353285);
  EXPECT_EQ(state.normal(0.001, 0.02), 0.009003144167344466);
  EXPECT_EQ(state.normal(0.001, 0.02), 0.020574759682114786);
}

TEST(NumpyRandomState_Unit, RefusesSeedsNumpyRefuses) {
  EXPECT_THROW(RandomState(4294967296ULL), std::invalid_argument);
}

}  // namespace
}  // namespace rl::numpy
