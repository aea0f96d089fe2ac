#include "rl/robust_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rl {
namespace {

void check_scores(const TaskScores& scores, const char* what) {
  if (scores.empty()) throw std::invalid_argument(std::string(what) + ": no tasks");
  for (std::size_t task = 0; task < scores.size(); ++task) {
    if (scores[task].empty()) {
      throw std::invalid_argument(std::string(what) + ": task " + std::to_string(task) +
                                  " has no runs");
    }
  }
}

// Each task's runs drawn again with replacement, as many as it has.
void resample(const TaskScores& scores, Rng& rng, TaskScores& out) {
  out.resize(scores.size());
  for (std::size_t task = 0; task < scores.size(); ++task) {
    const auto& runs = scores[task];
    out[task].resize(runs.size());
    for (auto& value : out[task]) {
      value = runs[static_cast<std::size_t>(uniform_int(rng, static_cast<int>(runs.size())))];
    }
  }
}

// numpy.percentile's linear interpolation; `sorted` is not empty, q in [0, 1].
double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

Interval percentile_interval(double estimate, std::vector<double> statistics, double confidence) {
  std::sort(statistics.begin(), statistics.end());
  return {estimate, quantile_of_sorted(statistics, 0.5 * (1.0 - confidence)),
          quantile_of_sorted(statistics, 0.5 * (1.0 + confidence))};
}

}  // namespace

double interquartile_mean(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("interquartile_mean: no values");
  const std::size_t cut = values.size() / 4;
  std::sort(values.begin(), values.end());
  const auto first = values.begin() + static_cast<long>(cut);
  const auto last = values.end() - static_cast<long>(cut);
  return std::accumulate(first, last, 0.0) / static_cast<double>(last - first);
}

double interquartile_mean(const TaskScores& scores) {
  check_scores(scores, "interquartile_mean");
  std::vector<double> pooled;
  for (const auto& runs : scores) pooled.insert(pooled.end(), runs.begin(), runs.end());
  return interquartile_mean(std::move(pooled));
}

void BootstrapOptions::validate() const {
  if (resamples < 1) {
    throw std::invalid_argument("BootstrapOptions: resamples must be >= 1, got " +
                                std::to_string(resamples));
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("BootstrapOptions: confidence must be in (0, 1), got " +
                                std::to_string(confidence));
  }
}

Interval bootstrap_interval(const TaskScores& scores,
                            const std::function<double(const TaskScores&)>& statistic, Rng& rng,
                            const BootstrapOptions& options) {
  options.validate();
  check_scores(scores, "bootstrap_interval");
  std::vector<double> statistics;
  statistics.reserve(static_cast<std::size_t>(options.resamples));
  TaskScores sample;
  for (int i = 0; i < options.resamples; ++i) {
    resample(scores, rng, sample);
    statistics.push_back(statistic(sample));
  }
  return percentile_interval(statistic(scores), std::move(statistics), options.confidence);
}

Interval iqm_interval(const TaskScores& scores, Rng& rng, const BootstrapOptions& options) {
  return bootstrap_interval(
      scores, [](const TaskScores& sample) { return interquartile_mean(sample); }, rng, options);
}

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) {
    throw std::invalid_argument("probability_of_improvement: an empty sample");
  }
  // U by ranks in O((n + m) log(n + m)): for each x, the y below it count 1 and
  // the y equal to it 1/2.
  std::vector<double> sorted_y = y;
  std::sort(sorted_y.begin(), sorted_y.end());
  double u = 0.0;
  for (double value : x) {
    const auto [equal_begin, equal_end] = std::equal_range(sorted_y.begin(), sorted_y.end(), value);
    u += static_cast<double>(equal_begin - sorted_y.begin()) +
         0.5 * static_cast<double>(equal_end - equal_begin);
  }
  return u / (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

double probability_of_improvement(const TaskScores& x, const TaskScores& y) {
  check_scores(x, "probability_of_improvement");
  check_scores(y, "probability_of_improvement");
  if (x.size() != y.size()) {
    throw std::invalid_argument("probability_of_improvement: " + std::to_string(x.size()) +
                                " tasks against " + std::to_string(y.size()));
  }
  double sum = 0.0;
  for (std::size_t task = 0; task < x.size(); ++task) {
    sum += probability_of_improvement(x[task], y[task]);
  }
  return sum / static_cast<double>(x.size());
}

Interval probability_of_improvement_interval(const TaskScores& x, const TaskScores& y, Rng& rng,
                                             const BootstrapOptions& options) {
  options.validate();
  const double estimate = probability_of_improvement(x, y);  // checks the shapes
  std::vector<double> statistics;
  statistics.reserve(static_cast<std::size_t>(options.resamples));
  TaskScores sample_x;
  TaskScores sample_y;
  for (int i = 0; i < options.resamples; ++i) {
    resample(x, rng, sample_x);
    resample(y, rng, sample_y);
    statistics.push_back(probability_of_improvement(sample_x, sample_y));
  }
  return percentile_interval(estimate, std::move(statistics), options.confidence);
}

}  // namespace rl
