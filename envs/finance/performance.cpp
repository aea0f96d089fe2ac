#include "envs/finance/performance.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "rl/stats.hpp"

namespace rl {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> excess(const std::vector<double>& returns,
                           const std::vector<double>& risk_free) {
  if (!risk_free.empty() && risk_free.size() != returns.size()) {
    throw std::invalid_argument(
        fmt::format("{} risk-free returns for {} periods", risk_free.size(), returns.size()));
  }
  std::vector<double> result = returns;
  for (std::size_t t = 0; t < risk_free.size(); ++t) result[t] -= risk_free[t];
  return result;
}

double mean_of(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

/// Sample standard deviation (ddof 1); NaN for fewer than two values.
double sample_std(const std::vector<double>& values) {
  if (values.size() < 2) return kNan;
  const double m = mean_of(values);
  double squares = 0;
  for (double v : values) squares += (v - m) * (v - m);
  return std::sqrt(squares / static_cast<double>(values.size() - 1));
}

}  // namespace

nlohmann::json Performance::to_json() const {
  auto number = [](double value) {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  };
  return {{"total_return", number(total_return)},
          {"cagr", number(cagr)},
          {"volatility", number(volatility)},
          {"sharpe", number(sharpe)},
          {"sortino", number(sortino)},
          {"max_drawdown", number(max_drawdown)},
          {"calmar", number(calmar)},
          {"turnover", number(turnover)},
          {"time_in_market", number(time_in_market)}};
}

double sharpe_ratio(const std::vector<double>& returns, const std::vector<double>& risk_free,
                    int periods_per_year) {
  // A riskless strategy (all cash) has no Sharpe ratio: its excess return
  // varies only with the rate, and the ratio would be noise over noise.
  if (!(sample_std(returns) > 0)) return kNan;
  const auto over = excess(returns, risk_free);
  const double spread = sample_std(over);
  if (!(spread > 0)) return kNan;
  return mean_of(over) / spread * std::sqrt(periods_per_year);
}

Performance performance(const std::vector<double>& equity, const std::vector<double>& positions,
                        const std::vector<double>& risk_free, int periods_per_year) {
  if (equity.size() < 2) throw std::invalid_argument("performance: need at least two equities");
  const std::size_t n = equity.size() - 1;
  if (positions.size() != n) {
    throw std::invalid_argument(
        fmt::format("performance: {} positions for {} periods", positions.size(), n));
  }
  if (periods_per_year < 1) throw std::invalid_argument("performance: periods_per_year < 1");
  for (double e : equity) {
    if (!(e > 0) || !std::isfinite(e)) {
      throw std::invalid_argument(fmt::format("performance: equity {} is not positive", e));
    }
  }
  std::vector<double> returns(n);
  for (std::size_t t = 0; t < n; ++t) returns[t] = equity[t + 1] / equity[t] - 1;
  const double years = static_cast<double>(n) / periods_per_year;
  const double growth = equity.back() / equity.front();

  Performance p;
  p.total_return = growth - 1;
  p.cagr = std::pow(growth, 1 / years) - 1;
  p.volatility = sample_std(returns) * std::sqrt(periods_per_year);
  p.sharpe = sharpe_ratio(returns, risk_free, periods_per_year);
  const auto over = excess(returns, risk_free);
  double downside = 0;
  for (double r : over) downside += std::min(r, 0.0) * std::min(r, 0.0);
  downside = std::sqrt(downside / static_cast<double>(n));
  p.sortino = downside > 0 && std::isfinite(p.sharpe)
                  ? mean_of(over) / downside * std::sqrt(periods_per_year)
                  : kNan;
  double peak = equity.front();
  for (double e : equity) {
    peak = std::max(peak, e);
    p.max_drawdown = std::min(p.max_drawdown, e / peak - 1);
  }
  p.calmar = p.max_drawdown < 0 ? p.cagr / -p.max_drawdown : kNan;
  double traded = 0, previous = 0;
  std::size_t invested = 0;
  for (double position : positions) {
    traded += std::abs(position - previous);
    previous = position;
    invested += position > 0;
  }
  p.turnover = traded / years;
  p.time_in_market = static_cast<double>(invested) / static_cast<double>(n);
  return p;
}

SharpeDifference sharpe_difference(const std::vector<double>& a, const std::vector<double>& b,
                                   const std::vector<double>& risk_free, int periods_per_year,
                                   int block, int resamples, Rng& rng) {
  if (a.size() != b.size() || a.size() < 2) {
    throw std::invalid_argument("sharpe_difference: two return series of one length, >= 2");
  }
  if (block < 1 || resamples < 1) {
    throw std::invalid_argument("sharpe_difference: block and resamples must be >= 1");
  }
  const std::size_t n = a.size();
  SharpeDifference result;
  result.estimate =
      sharpe_ratio(a, risk_free, periods_per_year) - sharpe_ratio(b, risk_free, periods_per_year);
  std::vector<double> differences;
  differences.reserve(static_cast<std::size_t>(resamples));
  std::vector<double> ra(n), rb(n), rf(risk_free.empty() ? 0 : n);
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t filled = 0; filled < n;) {
      const auto start = static_cast<std::size_t>(uniform_int(rng, static_cast<int>(n)));
      for (int k = 0; k < block && filled < n; ++k, ++filled) {
        const std::size_t t = (start + static_cast<std::size_t>(k)) % n;  // circular
        ra[filled] = a[t], rb[filled] = b[t];
        if (!rf.empty()) rf[filled] = risk_free[t];
      }
    }
    const double d =
        sharpe_ratio(ra, rf, periods_per_year) - sharpe_ratio(rb, rf, periods_per_year);
    if (std::isfinite(d)) differences.push_back(d);
  }
  if (differences.empty()) {
    result.low = result.high = kNan;
  } else {
    result.low = percentile(differences, 2.5);
    result.high = percentile(differences, 97.5);
  }
  return result;
}

}  // namespace rl
