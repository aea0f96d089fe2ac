#pragma once
// Small statistics used by evaluation and reports.

#include <vector>

namespace rl {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  ///< population standard deviation, as numpy's default
};

MeanStd mean_std(const std::vector<double>& values);

/// Mean of the last `window` values (all of them if fewer); 0 for none.
double trailing_mean(const std::vector<double>& values, std::size_t window);

/// At each index, the mean of the last (up to) `window` values: a learning curve's
/// moving average, by a running window sum.
std::vector<double> moving_mean(const std::vector<double>& values, std::size_t window);

}  // namespace rl
