#pragma once
// Small statistics used by evaluation and reports.

#include <utility>
#include <vector>

namespace rl {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  ///< population standard deviation, as numpy's default
};

MeanStd mean_std(const std::vector<double>& values);

/// numpy.percentile with its default (linear) interpolation, q in [0, 100];
/// throws std::invalid_argument for no values or q outside [0, 100].
double percentile(std::vector<double> values, double q);
/// The 50th percentile: the middle value, or the mean of the middle two.
inline double median(std::vector<double> values) { return percentile(std::move(values), 50.0); }

/// Mean of the last `window` values (all of them if fewer); 0 for none.
double trailing_mean(const std::vector<double>& values, std::size_t window);

/// At each index, the mean of the last (up to) `window` values: a learning curve's
/// moving average, by a running window sum.
std::vector<double> moving_mean(const std::vector<double>& values, std::size_t window);

}  // namespace rl
