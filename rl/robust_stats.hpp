#pragma once
// Robust aggregates of scores over runs, after rliable (Agarwal et al., "Deep
// Reinforcement Learning at the Edge of the Statistical Precipice", NeurIPS
// 2021): the interquartile mean, stratified-bootstrap confidence intervals, and
// the probability of improvement. Scores come grouped by task (an env, or a
// config): a stratum whose runs (seeds) the bootstrap resamples among
// themselves, so every resample keeps each task's number of runs.

#include <functional>
#include <vector>

#include "rl/random.hpp"

namespace rl {

/// One method's scores: scores[task][run]. Tasks may have different numbers of
/// runs; none may have none.
using TaskScores = std::vector<std::vector<double>>;

/// The mean of the middle half: scipy.stats.trim_mean(values, 0.25), which drops
/// floor(n / 4) values at each end (none below 4 values). Throws
/// std::invalid_argument for no values.
double interquartile_mean(std::vector<double> values);
/// rliable's aggregate IQM: the interquartile mean of every task's runs pooled.
double interquartile_mean(const TaskScores& scores);

/// A point estimate and a confidence interval around it.
struct Interval {
  double estimate = 0.0;
  double low = 0.0;
  double high = 0.0;
};

struct BootstrapOptions {
  /// Bootstrap resamples; rliable's get_interval_estimates takes 50,000, its
  /// performance profiles 2,000. >= 1.
  int resamples = 2000;
  /// Coverage of the interval, in (0, 1).
  double confidence = 0.95;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// The percentile interval of `statistic` over stratified bootstrap resamples of
/// `scores` (within each task, as many runs drawn with replacement as it has;
/// rliable's StratifiedBootstrap without task_bootstrap). The bounds are the
/// (1 - confidence) / 2 and (1 + confidence) / 2 quantiles of the resampled
/// statistics (linear interpolation); the estimate is the statistic of `scores`.
Interval bootstrap_interval(const TaskScores& scores,
                            const std::function<double(const TaskScores&)>& statistic, Rng& rng,
                            const BootstrapOptions& options = {});

/// interquartile_mean() with its stratified bootstrap interval.
Interval iqm_interval(const TaskScores& scores, Rng& rng, const BootstrapOptions& options = {});

/// P(X > Y) for one task: the Mann-Whitney U statistic over all n_x * n_y pairs,
/// a tie counting 1/2, divided by n_x * n_y. Throws std::invalid_argument for an
/// empty sample.
double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y);
/// rliable's average probability of improvement: the per-task P(X > Y), averaged
/// over tasks. `x` and `y` need the same number of tasks (runs may differ).
double probability_of_improvement(const TaskScores& x, const TaskScores& y);
/// The average probability of improvement with its bootstrap interval, `x` and
/// `y` resampled independently, each within its tasks (rliable's
/// StratifiedIndependentBootstrap).
Interval probability_of_improvement_interval(const TaskScores& x, const TaskScores& y, Rng& rng,
                                             const BootstrapOptions& options = {});

}  // namespace rl
