#include "rl/robust_stats.hpp"

#include <gtest/gtest.h>

namespace rl {
namespace {

TEST(RobustStats_Unit, InterquartileMeanIsScipysTrimMean) {
  // floor(8 / 4) = 2 dropped at each end of -50, 1, 2, 3, 4, 5, 6, 100.
  EXPECT_DOUBLE_EQ(interquartile_mean({100, 1, 2, 3, -50, 4, 5, 6}), 3.5);
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 3, 4, 5, 6, 7, 8}), 4.5);
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 30}), 11.0);         // fewer than 4: nothing dropped
  EXPECT_DOUBLE_EQ(interquartile_mean({1, 2, 3, 4, 1000}), 3.0);  // one dropped at each end
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{7}), 7.0);
  // Tasks are pooled.
  EXPECT_DOUBLE_EQ(interquartile_mean(TaskScores{{100, 1, 2, 3}, {-50, 4, 5, 6}}), 3.5);
  EXPECT_THROW(interquartile_mean(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(interquartile_mean(TaskScores{{1.0}, {}}), std::invalid_argument);
}

TaskScores normal_scores(int tasks, int runs, Rng& rng) {
  TaskScores scores(static_cast<std::size_t>(tasks));
  for (int t = 0; t < tasks; ++t) {
    for (int r = 0; r < runs; ++r) scores[t].push_back(t + standard_normal(rng));
  }
  return scores;
}

TEST(RobustStats_Unit, IqmIntervalHoldsTheEstimateAndNarrowsWithMoreSeeds) {
  Rng data(1);
  const TaskScores few = normal_scores(3, 5, data);
  const TaskScores many = normal_scores(3, 80, data);
  Rng rng(2);
  const Interval a = iqm_interval(few, rng);
  const Interval b = iqm_interval(many, rng);
  for (const auto& interval : {a, b}) {
    EXPECT_LT(interval.low, interval.estimate);
    EXPECT_GT(interval.high, interval.estimate);
  }
  EXPECT_DOUBLE_EQ(a.estimate, interquartile_mean(few));
  // The width shrinks about as 1 / sqrt(runs): by 4 from 5 to 80 runs.
  EXPECT_LT(b.high - b.low, 0.5 * (a.high - a.low));
  // Same generator state, same interval.
  Rng again(2);
  const Interval a2 = iqm_interval(few, again);
  EXPECT_EQ(a.low, a2.low);
  EXPECT_EQ(a.high, a2.high);
  // A wider coverage gives a wider interval on the same resamples.
  Rng r90(3);
  Rng r99(3);
  BootstrapOptions narrow;
  narrow.confidence = 0.9;
  BootstrapOptions wide;
  wide.confidence = 0.99;
  const Interval i90 = iqm_interval(many, r90, narrow);
  const Interval i99 = iqm_interval(many, r99, wide);
  EXPECT_LT(i99.low, i90.low);
  EXPECT_GT(i99.high, i90.high);
}

TEST(RobustStats_Unit, TheBootstrapResamplesWithinEachTask) {
  // Every resample keeps four runs of each task, so the pooled IQM of
  // 0,0,0,0,10,10,10,10 (the middle 0, 0, 10, 10) never moves; resampling the
  // pooled runs would.
  Rng rng(0);
  const Interval interval = iqm_interval(TaskScores{{0, 0, 0, 0}, {10, 10, 10, 10}}, rng);
  EXPECT_EQ(interval.estimate, 5.0);
  EXPECT_EQ(interval.low, 5.0);
  EXPECT_EQ(interval.high, 5.0);

  BootstrapOptions bad;
  bad.resamples = 0;
  EXPECT_THROW(iqm_interval(TaskScores{{1.0}}, rng, bad), std::invalid_argument);
  bad = {};
  bad.confidence = 1.0;
  EXPECT_THROW(iqm_interval(TaskScores{{1.0}}, rng, bad), std::invalid_argument);
}

TEST(RobustStats_Unit, ProbabilityOfImprovementCountsTiesAsHalf) {
  EXPECT_EQ(probability_of_improvement({5, 6, 7}, {1, 2}), 1.0);
  EXPECT_EQ(probability_of_improvement({1, 2}, {5, 6, 7}), 0.0);
  EXPECT_EQ(probability_of_improvement({1, 2, 3}, {1, 2, 3}), 0.5);
  EXPECT_EQ(probability_of_improvement({1, 2}, {2, 3}), 0.125);  // one tie of four pairs
  EXPECT_EQ(probability_of_improvement({2, 2}, {2}), 0.5);
  // Averaged over tasks.
  EXPECT_EQ(probability_of_improvement(TaskScores{{5}, {1}}, TaskScores{{1}, {5}}), 0.5);
  EXPECT_THROW(probability_of_improvement(TaskScores{{1}}, TaskScores{{1}, {2}}),
               std::invalid_argument);
  EXPECT_THROW(probability_of_improvement(std::vector<double>{}, {1.0}), std::invalid_argument);

  // The sorted count equals counting every pair, ties included.
  Rng rng(9);
  std::vector<double> x;
  std::vector<double> y;
  for (int i = 0; i < 40; ++i) x.push_back(uniform_int(rng, 6));
  for (int i = 0; i < 30; ++i) y.push_back(uniform_int(rng, 6));
  double pairs = 0.0;
  for (double a : x) {
    for (double b : y) pairs += a > b ? 1.0 : a == b ? 0.5 : 0.0;
  }
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y), pairs / (40 * 30));
}

TEST(RobustStats_Unit, ProbabilityOfImprovementInterval) {
  Rng rng(4);
  const TaskScores low{{1, 2, 3, 4}, {10, 11, 12}};
  const TaskScores high{{5, 6, 7}, {20, 21, 22, 23, 24}};
  const Interval separated = probability_of_improvement_interval(high, low, rng);
  EXPECT_EQ(separated.estimate, 1.0);
  EXPECT_EQ(separated.low, 1.0);
  EXPECT_EQ(separated.high, 1.0);

  Rng data(5);
  const TaskScores a = normal_scores(2, 10, data);
  const Interval same = probability_of_improvement_interval(a, a, rng);
  EXPECT_EQ(same.estimate, 0.5);
  EXPECT_LT(same.low, 0.5);
  EXPECT_GT(same.high, 0.5);
  EXPECT_GT(same.low, 0.0);
  EXPECT_LT(same.high, 1.0);
}

}  // namespace
}  // namespace rl
