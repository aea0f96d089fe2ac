#include "rl/study/parzen_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rl::study {
namespace {

TEST(ParzenEstimator_Unit, GammaAndWeightsAreOptunasDefaults) {
  EXPECT_EQ(tpe_gamma(0), 0);
  EXPECT_EQ(tpe_gamma(1), 1);
  EXPECT_EQ(tpe_gamma(10), 1);
  EXPECT_EQ(tpe_gamma(11), 2);
  EXPECT_EQ(tpe_gamma(100), 10);
  EXPECT_EQ(tpe_gamma(241), 25);
  EXPECT_EQ(tpe_gamma(1000), 25);

  EXPECT_TRUE(tpe_weights(0).empty());
  EXPECT_EQ(tpe_weights(24), std::vector<double>(24, 1.0));
  const auto one_ramp = tpe_weights(26);  // numpy.linspace(1/26, 1, 1) is [1/26]
  ASSERT_EQ(one_ramp.size(), 26u);
  EXPECT_DOUBLE_EQ(one_ramp[0], 1.0 / 26);
  EXPECT_DOUBLE_EQ(one_ramp[1], 1.0);
  const auto weights = tpe_weights(30);  // linspace(1/30, 1, 5), then 25 ones
  ASSERT_EQ(weights.size(), 30u);
  const double first = 1.0 / 30;
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(weights[i], first + (1 - first) * i / 4) << i;
  for (int i = 5; i < 30; ++i) EXPECT_DOUBLE_EQ(weights[i], 1.0) << i;
}

TEST(ParzenEstimator_Unit, KernelWidthsFollowOptunasRules) {
  // Sorted with the bounds: 0 | 2 3 7 | 10. Widths are the larger gap to a
  // neighbour (3 -> 4, 7 -> 4), except the outermost, which take the gap to their
  // inner neighbour (2 -> 1); the magic clip raises 1 to 10 / min(100, 1 + 4).
  const ParzenEstimator estimator(Param::floating(0, 10), {7, 2, 3}, {1, 1, 1});
  EXPECT_EQ(estimator.mus(), (std::vector<double>{7, 2, 3, 5}));
  EXPECT_EQ(estimator.sigmas(), (std::vector<double>{4, 2, 4, 10}));
  EXPECT_EQ(estimator.weights(), (std::vector<double>(4, 0.25)));

  // consider_endpoints: the outermost kernels may reach to the bounds; without
  // the magic clip, width 1 stays.
  ParzenOptions options;
  options.consider_endpoints = true;
  options.consider_magic_clip = false;
  const ParzenEstimator wide(Param::floating(0, 10), {7, 2, 3}, {1, 1, 1}, options);
  EXPECT_EQ(wide.sigmas(), (std::vector<double>{4, 2, 4, 10}));
  options.consider_endpoints = false;
  const ParzenEstimator narrow(Param::floating(0, 10), {7, 2, 3}, {1, 1, 1}, options);
  EXPECT_EQ(narrow.sigmas(), (std::vector<double>{4, 1, 4, 10}));

  // An int widens its bounds by half a step: [-1, 11]; one observation takes the
  // larger gap to the bounds (7), the clip is 12 / 3.
  const ParzenEstimator integer(Param::integer(0, 10, 2), {4}, {1});
  EXPECT_EQ(integer.mus(), (std::vector<double>{4, 5}));
  EXPECT_EQ(integer.sigmas(), (std::vector<double>{7, 12}));

  // A log scale works on log values.
  const ParzenEstimator log_scale(Param::floating(1, 100, /*log=*/true), {10}, {1});
  EXPECT_NEAR(log_scale.mus()[0], std::log(10.0), 1e-12);
  EXPECT_NEAR(log_scale.sigmas()[0], std::log(10.0), 1e-12);
  EXPECT_NEAR(log_scale.sigmas()[1], std::log(100.0), 1e-12);

  // No observations: the prior alone.
  const ParzenEstimator prior(Param::floating(0, 10), {}, {});
  EXPECT_EQ(prior.weights(), (std::vector<double>{1.0}));
  EXPECT_EQ(prior.sigmas(), (std::vector<double>{10}));

  // The prior's weight against observations weighted by the ramp.
  ParzenOptions light;
  light.prior_weight = 0.5;
  const ParzenEstimator weighted(Param::floating(0, 10), {1, 2}, {0.5, 1.0}, light);
  EXPECT_EQ(weighted.weights(), (std::vector<double>{0.25, 0.5, 0.25}));
  EXPECT_THROW(ParzenEstimator(Param::floating(0, 1), {0.5}, {}), std::invalid_argument);
  EXPECT_THROW(ParzenEstimator(Param::floating(0, 1), {0.5}, {-1}), std::invalid_argument);
}

TEST(ParzenEstimator_Unit, ContinuousDensityIntegratesToOne) {
  for (bool log : {false, true}) {
    const Param param = log ? Param::floating(0.01, 10, true) : Param::floating(0, 10);
    const ParzenEstimator estimator(param, {0.02, 2, 3, 7, 7.01}, std::vector<double>(5, 1.0));
    // log_pdf is a density of x, or of log(x) on a log scale.
    const double low = log ? std::log(param.low) : param.low;
    const double high = log ? std::log(param.high) : param.high;
    const int n = 200000;
    double integral = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = low + (high - low) * (i + 0.5) / n;
      integral += std::exp(estimator.log_pdf(log ? std::exp(t) : t)) * (high - low) / n;
    }
    EXPECT_NEAR(integral, 1.0, 1e-6) << "log " << log;
    EXPECT_EQ(estimator.log_pdf(param.high * 1.01), -INFINITY);
  }
}

TEST(ParzenEstimator_Unit, DiscreteMassesSumToOne) {
  const Param step = Param::integer(0, 10, 2);
  const ParzenEstimator estimator(step, {4, 4, 10}, {1, 1, 1});
  double total = 0.0;
  for (int x = 0; x <= 10; x += 2) total += std::exp(estimator.log_pdf(x));
  EXPECT_NEAR(total, 1.0, 1e-12);

  const Param log_int = Param::integer(1, 64, 1, /*log=*/true);
  const ParzenEstimator log_estimator(log_int, {2, 3, 50}, {1, 1, 1});
  total = 0.0;
  for (int x = 1; x <= 64; ++x) total += std::exp(log_estimator.log_pdf(x));
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(ParzenEstimator_Unit, CategoricalIsWeightedCountsWithAPrior) {
  // Kernels: each observation's row is prior_weight / 4 everywhere plus 1 at its
  // choice, normalised; the prior's row is uniform; kernel weights 1/4 each.
  const ParzenEstimator estimator(Param::categorical({"a", "b", "c"}), {0, 0, 2}, {1, 1, 1});
  const double with = 1.25 / 1.75;
  const double without = 0.25 / 1.75;
  const double p_a = 0.25 * (2 * with + without + 1.0 / 3);
  const double p_b = 0.25 * (3 * without + 1.0 / 3);
  const double p_c = 0.25 * (2 * without + with + 1.0 / 3);
  EXPECT_NEAR(std::exp(estimator.log_pdf(0)), p_a, 1e-12);
  EXPECT_NEAR(std::exp(estimator.log_pdf(1)), p_b, 1e-12);
  EXPECT_NEAR(std::exp(estimator.log_pdf(2)), p_c, 1e-12);
  EXPECT_NEAR(p_a + p_b + p_c, 1.0, 1e-12);

  Rng rng(3);
  std::vector<int> counts(3, 0);
  const int n = 40000;
  for (int i = 0; i < n; ++i) ++counts[static_cast<std::size_t>(estimator.sample(rng))];
  EXPECT_NEAR(counts[0] / double(n), p_a, 0.01);
  EXPECT_NEAR(counts[1] / double(n), p_b, 0.01);
  EXPECT_NEAR(counts[2] / double(n), p_c, 0.01);
}

// Draws follow the density: the fraction of draws below a point matches the
// integral of exp(log_pdf) up to it (a test of the truncated-normal sampler).
TEST(ParzenEstimator_Unit, DrawsFollowTheDensity) {
  const Param param = Param::floating(0, 10);
  const ParzenEstimator estimator(param, {0.5, 2, 3, 9.5}, {1, 1, 1, 1});
  Rng rng(11);
  const int n = 40000;
  std::vector<double> draws;
  for (int i = 0; i < n; ++i) {
    draws.push_back(estimator.sample(rng));
    ASSERT_GE(draws.back(), 0.0);
    ASSERT_LE(draws.back(), 10.0);
  }
  for (double point : {0.5, 1.0, 2.5, 5.0, 9.0}) {
    double mass = 0.0;
    const int m = 20000;
    for (int i = 0; i < m; ++i)
      mass += std::exp(estimator.log_pdf(point * (i + 0.5) / m)) * point / m;
    const double below =
        std::count_if(draws.begin(), draws.end(), [&](double x) { return x <= point; });
    EXPECT_NEAR(below / n, mass, 0.01) << point;
  }

  // Ints land on the step, each about as often as its mass.
  const Param step = Param::integer(0, 10, 2);
  const ParzenEstimator discrete(step, {4, 10}, {1, 1});
  std::vector<int> counts(6, 0);
  for (int i = 0; i < n; ++i) {
    const double x = discrete.sample(rng);
    ASSERT_TRUE(step.contains(x)) << x;
    ++counts[static_cast<std::size_t>(x / 2)];
  }
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(counts[k] / double(n), std::exp(discrete.log_pdf(2 * k)), 0.01) << 2 * k;
  }
}

// Tightly clustered observations give narrow kernels, whose tails at the far
// bound are about 60 widths away (without the prior, which would cover them):
// the density must stay finite there.
TEST(ParzenEstimator_Unit, FarTailsStayFinite) {
  ParzenOptions no_prior;
  no_prior.prior_weight = 0.0;
  const ParzenEstimator narrow(Param::floating(0, 1), std::vector<double>(60, 0.001),
                               std::vector<double>(60, 1.0), no_prior);
  EXPECT_TRUE(std::isfinite(narrow.log_pdf(1.0)));
  EXPECT_GT(narrow.log_pdf(0.001), narrow.log_pdf(1.0));
  const ParzenEstimator discrete(Param::integer(0, 1000), std::vector<double>(60, 0.0),
                                 std::vector<double>(60, 1.0), no_prior);
  EXPECT_TRUE(std::isfinite(discrete.log_pdf(1000)));
  EXPECT_LT(discrete.log_pdf(1000), -1000.0);
  Rng rng(5);
  for (int i = 0; i < 1000; ++i) {
    const double x = narrow.sample(rng);
    ASSERT_TRUE(x >= 0.0 && x <= 1.0) << x;
  }
}

}  // namespace
}  // namespace rl::study
