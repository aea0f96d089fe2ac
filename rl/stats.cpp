#include "rl/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rl {

MeanStd mean_std(const std::vector<double>& values) {
  if (values.empty()) return {};
  const double n = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / n)};
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("percentile of no values");
  if (!(q >= 0.0 && q <= 100.0)) {
    throw std::invalid_argument("percentile: q must be in [0, 100], got " + std::to_string(q));
  }
  std::sort(values.begin(), values.end());
  const double position = q / 100.0 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

double trailing_mean(const std::vector<double>& values, std::size_t window) {
  if (values.empty() || window == 0) return 0.0;
  const std::size_t count = std::min(window, values.size());
  return std::accumulate(values.end() - static_cast<long>(count), values.end(), 0.0) /
         static_cast<double>(count);
}

std::vector<double> moving_mean(const std::vector<double>& values, std::size_t window) {
  std::vector<double> result;
  result.reserve(values.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sum += values[i] - (window > 0 && i >= window ? values[i - window] : 0.0);
    result.push_back(sum / static_cast<double>(std::min(i + 1, window == 0 ? i + 1 : window)));
  }
  return result;
}

}  // namespace rl
