#include "envs/finance/backtest.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace rl {
namespace {

/// The total return from period `from` to period `to` (from < to).
double compound_return(const MarketSeries& series, std::size_t from, std::size_t to) {
  double growth = 1;
  for (std::size_t t = from + 1; t <= to; ++t) growth *= 1 + series.total_return(t);
  return growth - 1;
}

}  // namespace

const std::vector<Baseline>& trading_baselines() {
  static const std::vector<Baseline> baselines{
      {"buy_and_hold", [](const MarketSeries&, std::size_t, Rng&) { return 1.0; }},
      {"cash", [](const MarketSeries&, std::size_t, Rng&) { return 0.0; }},
      {"random", [](const MarketSeries&, std::size_t,
                    Rng& rng) { return kDiscretePositions[uniform_int(rng, 3)]; }},
      {"ma_10",
       [](const MarketSeries& series, std::size_t t, Rng&) {
         if (t + 1 < 10) return 1.0;  // too early to tell: stay in, as the index does
         double mean = 0;
         for (std::size_t k = 0; k < 10; ++k) mean += series.prices[t - k];
         return series.prices[t] > mean / 10 ? 1.0 : 0.0;
       }},
      {"momentum_12_1",
       [](const MarketSeries& series, std::size_t t, Rng&) {
         if (t < 12) return 1.0;
         return compound_return(series, t - 12, t - 1) > 0 ? 1.0 : 0.0;
       }},
  };
  return baselines;
}

std::vector<double> risk_free_returns(const MarketSeries& series, std::size_t first,
                                      std::size_t last) {
  std::vector<double> returns;
  if (series.layout != MarketSeries::Layout::kShillerMonthly) {
    return std::vector<double>(last - first, 0.0);
  }
  // The last rate known at or before `first`, carried through months without one.
  std::optional<double> known;
  for (std::size_t t = 0; t <= first; ++t) {
    if (series.long_rates[t]) known = series.long_rates[t];
  }
  for (std::size_t t = first; t < last; ++t) {
    if (series.long_rates[t]) known = series.long_rates[t];
    returns.push_back(known ? *known / 100 / series.periods_per_year() : 0.0);
  }
  return returns;
}

Backtest run_backtest(StockTrading<Eigen::VectorXf>& env, const PositionRule& rule,
                      std::uint64_t seed) {
  Rng rng(derive_seed(seed, "backtest rule"));
  return run_backtest(
      env, [&](const Eigen::VectorXf&) { return rule(env.series(), env.period(), rng); }, seed);
}

Backtest run_backtest(StockTrading<Eigen::VectorXf>& env, const ObservationPolicy& policy,
                      std::uint64_t seed, EpisodeRecorder* recorder) {
  Eigen::VectorXf observation = env.reset(seed);
  if (recorder) recorder->start(env);
  Backtest result;
  const auto& series = env.series();
  result.dates.push_back(series.dates[env.period()]);
  result.equity.push_back(env.equity());
  Eigen::VectorXf action(1);
  for (;;) {
    const double position = policy(observation);
    if (!(position >= 0 && position <= 1)) {
      throw std::invalid_argument(
          fmt::format("run_backtest: a strategy chose the position {} at {}, outside [0, 1]",
                      position, series.dates[env.period()].text()));
    }
    action[0] = static_cast<float>(position);
    const auto step = env.step(action);
    observation = step.observation;
    result.positions.push_back(static_cast<double>(action[0]));
    result.dates.push_back(series.dates[env.period()]);
    result.equity.push_back(env.equity());
    if (recorder) recorder->step(env, step.done());
    if (step.done()) break;
  }
  result.risk_free = risk_free_returns(series, env.first_period(), env.period());
  result.performance =
      performance(result.equity, result.positions, result.risk_free, series.periods_per_year());
  return result;
}

}  // namespace rl
