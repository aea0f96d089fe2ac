// Running statistics and the normalisation wrappers.
#include "rl/normalize.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "envs/registry.hpp"
#include "rl/random.hpp"
#include "rl/stats.hpp"

namespace rl {
namespace {

TEST(RunningMeanStd_Unit, MatchesTheBatchStatisticsAndMergesInAnyOrder) {
  RunningMeanStd one_by_one(2), merged(2);
  Rng rng(3);
  std::vector<std::array<float, 2>> samples;
  for (int i = 0; i < 1000; ++i) {
    samples.push_back({static_cast<float>(5 + 2 * standard_normal(rng)),
                       static_cast<float>(-1 + 0.1 * standard_normal(rng))});
    one_by_one.update(samples.back().data());
  }
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(2), var = Eigen::VectorXd::Zero(2);
  for (const auto& s : samples) mean += Eigen::Vector2d(s[0], s[1]);
  mean /= samples.size();
  for (const auto& s : samples) var += (Eigen::Vector2d(s[0], s[1]) - mean).cwiseAbs2();
  var /= samples.size();
  EXPECT_NEAR(one_by_one.mean()[0], mean[0], 1e-6);
  EXPECT_NEAR(one_by_one.mean()[1], mean[1], 1e-6);
  EXPECT_NEAR(one_by_one.variance()[0], var[0], 1e-3);
  EXPECT_NEAR(one_by_one.variance()[1], var[1], 1e-5);
  merged.merge(mean, var, 1000);
  EXPECT_NEAR(merged.mean()[0], one_by_one.mean()[0], 1e-6);
  EXPECT_NEAR(merged.variance()[0], one_by_one.variance()[0], 1e-3);

  std::stringstream file;
  one_by_one.save(file);
  RunningMeanStd loaded(2);
  loaded.load(file);
  EXPECT_EQ(loaded.mean(), one_by_one.mean());
  EXPECT_EQ(loaded.variance(), one_by_one.variance());
  RunningMeanStd wrong_size(3);
  std::stringstream again;
  one_by_one.save(again);
  wrong_size.load(again);
  EXPECT_TRUE(again.fail());
}

TEST(NormalizeObservation_Unit, ObservationsComeOutStandardisedAndStatsAreShared) {
  auto stats = std::make_shared<NormalizerStats>(4);
  NormalizeObservation<int> a(make_env<Eigen::VectorXf, int>("CartPole-v1"), stats);
  NormalizeObservation<int> b(make_env<Eigen::VectorXf, int>("CartPole-v1"), stats);
  EXPECT_TRUE(std::isinf(std::get<Box>(a.observation_space()).high[0]));
  std::vector<double> first;
  Rng rng(1);
  int observations = 0;
  for (auto* env : {&a, &b}) {
    env->reset(observations);
    ++observations;
    for (int t = 0; t < 3000; ++t) {
      const auto step = env->step(uniform_int(rng, 2));
      first.push_back(step.observation[0]);
      ++observations;
      if (step.done()) env->reset(), ++observations;
    }
  }
  EXPECT_NEAR(stats->stats.count(), observations, 1e-3) << "both envs feed one statistic";
  // The later observations, normalised with nearly settled statistics.
  const std::vector<double> late(first.end() - 2000, first.end());
  const auto ms = mean_std(late);
  EXPECT_NEAR(ms.mean, 0.0, 0.3);
  EXPECT_NEAR(ms.std, 1.0, 0.3);

  stats->updating = false;
  const double count = stats->stats.count();
  a.reset(0);
  a.step(0);
  EXPECT_EQ(stats->stats.count(), count) << "frozen statistics do not move";
  EXPECT_THROW(NormalizeObservation<int>(make_env<Eigen::VectorXf, int>("CartPole-v1"),
                                         std::make_shared<NormalizerStats>(3)),
               std::invalid_argument);
}

TEST(NormalizeReward_Unit, DividesByTheStdOfTheDiscountedReturn) {
  // CartPole pays 1 per step: the discounted return runs 1, 1 + g, 1 + g + g^2, ...
  const double gamma = 0.5;
  auto scaler = std::make_shared<RewardScaler>(1, gamma);
  NormalizeReward<Eigen::VectorXf, int> env(make_env<Eigen::VectorXf, int>("CartPole-v1"), scaler,
                                            0);
  env.reset(0);
  RunningMeanStd expected(1);
  double g = 0;
  for (int t = 0; t < 5; ++t) {
    const auto step = env.step(t % 2);
    g = g * gamma + 1.0;
    const float sample = static_cast<float>(g);
    expected.update(&sample);
    EXPECT_NEAR(step.reward, 1.0 / std::sqrt(expected.variance()[0] + 1e-8), 1e-9) << t;
  }
}

TEST(RewardScaler_Unit, RestartsTheReturnAfterAnEpisodeAndRoundTrips) {
  RewardScaler scaler(2, 1.0);
  scaler.scale(0, 1.0, false);
  scaler.scale(0, 1.0, true);  // env 0's return was 2, then restarts
  scaler.scale(1, 5.0, false);
  std::stringstream file;
  scaler.save(file);
  RewardScaler copy(2, 1.0);
  copy.load(file);
  ASSERT_FALSE(file.fail());
  EXPECT_EQ(copy.stats().mean(), scaler.stats().mean());
  // Env 0 starts again from 0 and env 1 continues from 5, in both.
  EXPECT_EQ(copy.scale(0, 1.0, false), scaler.scale(0, 1.0, false));
  EXPECT_EQ(copy.scale(1, 1.0, false), scaler.scale(1, 1.0, false));
  EXPECT_NEAR(scaler.stats().mean()[0], (1 + 2 + 5 + 1 + 6) / 5.0, 1e-3);
  RewardScaler other(3, 1.0);
  std::stringstream again;
  scaler.save(again);
  other.load(again);
  EXPECT_TRUE(again.fail());
}

}  // namespace
}  // namespace rl
