#include "rl/stats.hpp"

#include <cmath>
#include <numeric>

namespace rl {

MeanStd mean_std(const std::vector<double>& values) {
  if (values.empty()) return {};
  const double n = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / n)};
}

double trailing_mean(const std::vector<double>& values, std::size_t window) {
  if (values.empty() || window == 0) return 0.0;
  const std::size_t count = std::min(window, values.size());
  return std::accumulate(values.end() - static_cast<long>(count), values.end(), 0.0) /
         static_cast<double>(count);
}

}  // namespace rl
