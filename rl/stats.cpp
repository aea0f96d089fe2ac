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
