// Backtests through StockTrading-v0: buy-and-hold earns the index's total
// return less one purchase, cash earns nothing, the timing rules use only the
// past, and the risk-free rate carries over months without one.
#include "envs/finance/backtest.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rl {
namespace {

const Baseline& baseline(const std::string& name) {
  for (const auto& b : trading_baselines()) {
    if (b.name == name) return b;
  }
  throw std::invalid_argument(name);
}

StockTrading<Eigen::VectorXf> sp500(const std::string& start, const std::string& end) {
  StockTradingParams params;
  params.start = parse_date(start);
  params.end = parse_date(end);
  params.box_positions = true;
  return StockTrading<Eigen::VectorXf>(params, load_market_csv(default_market_data()));
}

TEST(Backtest_Reference, BuyAndHoldEarnsTheTotalReturnLessOnePurchase) {
  auto env = sp500("1950-01-01", "1959-12-01");
  const auto held = run_backtest(env, baseline("buy_and_hold").rule, 0);
  const auto& series = env.series();
  double growth = 1;
  for (std::size_t t = env.first_period() + 1; t <= env.last_period(); ++t) {
    growth *= 1 + series.total_return(t);
  }
  EXPECT_NEAR(held.equity.back(), (1 - 0.001) * growth, 1e-9 * growth);
  EXPECT_EQ(held.dates.front().text(), "1950-01-01");
  EXPECT_EQ(held.dates.back().text(), "1959-12-01");
  EXPECT_EQ(held.positions.size(), 119u);
  EXPECT_NEAR(held.performance.turnover, 1.0 / (119.0 / 12), 1e-12) << "one purchase";
  EXPECT_EQ(held.performance.time_in_market, 1.0);
  // The 1950s: the S&P 500 returned about 19-20 % a year with dividends.
  EXPECT_GT(held.performance.cagr, 0.17);
  EXPECT_LT(held.performance.cagr, 0.22);

  const auto cash = run_backtest(env, baseline("cash").rule, 0);
  EXPECT_EQ(cash.equity.back(), 1.0);
  EXPECT_EQ(cash.performance.time_in_market, 0.0);
}

TEST(Backtest_Unit, TimingRulesSeeOnlyThePast) {
  auto series = load_market_csv(default_market_data());
  const std::size_t t = 800;
  Rng rng(0);
  for (const char* name : {"ma_10", "momentum_12_1"}) {
    const double before = baseline(name).rule(series, t, rng);
    MarketSeries changed = series;
    for (std::size_t i = t + 1; i < changed.size(); ++i) changed.prices[i] *= 3;
    EXPECT_EQ(baseline(name).rule(changed, t, rng), before) << name;
  }
  // ma_10 is out when the price is below its 10-month mean.
  MarketSeries falling = series;
  for (std::size_t k = 0; k < 10; ++k) falling.prices[t - k] = 100.0 + static_cast<double>(k);
  EXPECT_EQ(baseline("ma_10").rule(falling, t, rng), 0.0);
}

TEST(Backtest_Unit, RiskFreeReturnsCarryTheLastKnownRate) {
  const auto series = load_market_csv(default_market_data());
  const std::size_t last = series.size() - 1;
  const auto rates = risk_free_returns(series, last - 40, last);
  ASSERT_EQ(rates.size(), 40u);
  // The file's rates stop after 2023-09; later months keep that rate.
  std::optional<double> known;
  for (std::size_t t = 0; t < series.size(); ++t) {
    if (series.long_rates[t]) known = series.long_rates[t];
  }
  EXPECT_DOUBLE_EQ(rates.back(), *known / 100 / 12);
  EXPECT_GT(rates.front(), 0.0);
}

}  // namespace
}  // namespace rl
