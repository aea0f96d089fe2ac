// Backtest statistics against values computed by hand on a three-month
// series, and the block-bootstrap interval of a Sharpe difference.
#include "envs/finance/performance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rl {
namespace {

TEST(Performance_Unit, MatchesHandComputedStatistics) {
  // Monthly returns +10 %, -10 %, +10 %: mean 1/30, sample std 0.11547 = 0.4 / sqrt(12).
  const std::vector<double> equity{1.0, 1.1, 0.99, 1.089};
  const std::vector<double> positions{1.0, 1.0, 0.5};
  const auto p = performance(equity, positions, {}, 12);
  EXPECT_NEAR(p.total_return, 0.089, 1e-12);
  EXPECT_NEAR(p.cagr, std::pow(1.089, 4.0) - 1, 1e-12) << "three months are a quarter of a year";
  EXPECT_NEAR(p.volatility, 0.4, 1e-12);
  EXPECT_NEAR(p.sharpe, 1.0, 1e-12);
  EXPECT_NEAR(p.sortino, 2.0, 1e-12) << "downside deviation sqrt(0.01 / 3)";
  EXPECT_NEAR(p.max_drawdown, 0.99 / 1.1 - 1, 1e-12);
  EXPECT_NEAR(p.calmar, p.cagr / 0.1, 1e-9);
  EXPECT_NEAR(p.turnover, 1.5 / 0.25, 1e-12) << "in 1, hold, half out: 1.5 of the portfolio";
  EXPECT_EQ(p.time_in_market, 1.0);
}

TEST(Performance_Unit, RiskFreeReturnsAreSubtractedAndCashHasNoSharpe) {
  const std::vector<double> equity{1.0, 1.1, 0.99, 1.089};
  const auto with_rate = performance(equity, {1, 1, 1}, {0.01, 0.01, 0.01}, 12);
  EXPECT_NEAR(with_rate.sharpe, (1.0 / 30 - 0.01) / (0.4 / std::sqrt(12.0)) * std::sqrt(12.0),
              1e-12);
  const auto cash = performance({1.0, 1.0, 1.0}, {0, 0}, {}, 12);
  EXPECT_TRUE(std::isnan(cash.sharpe)) << "no spread, no ratio";
  EXPECT_TRUE(std::isnan(cash.calmar)) << "no drawdown";
  EXPECT_EQ(cash.time_in_market, 0.0);
  EXPECT_TRUE(cash.to_json()["sharpe"].is_null());
  EXPECT_THROW(performance({1.0, -1.0}, {1}, {}, 12), std::invalid_argument);
  EXPECT_THROW(performance({1.0, 1.1}, {1, 1}, {}, 12), std::invalid_argument);
}

TEST(Performance_Unit, SharpeDifferenceIntervalCoversWhatItShould) {
  Rng rng(5);
  std::vector<double> market, better;
  for (int t = 0; t < 240; ++t) {
    market.push_back(0.005 + 0.04 * standard_normal(rng));
    better.push_back(market.back() + 0.004);  // the same risk, more return
  }
  Rng bootstrap(1);
  const auto same = sharpe_difference(market, market, {}, 12, 12, 500, bootstrap);
  EXPECT_EQ(same.estimate, 0.0);
  EXPECT_EQ(same.low, 0.0);
  EXPECT_EQ(same.high, 0.0);
  const auto gain = sharpe_difference(better, market, {}, 12, 12, 500, bootstrap);
  EXPECT_GT(gain.estimate, 0.0);
  EXPECT_GT(gain.low, 0.0) << "every block carries the same extra return";
  EXPECT_LE(gain.low, gain.estimate);
  EXPECT_GE(gain.high, gain.estimate);
}

}  // namespace
}  // namespace rl
