#pragma once
// How a trading strategy did: the statistics a backtest reports (after
// pyfolio / empyrical's definitions), from the equity curve and the positions
// held, period by period.
//
// With equity E_0 .. E_n, period returns R_t = E_t / E_{t-1} - 1, risk-free
// returns f_t per period, p periods a year and years n / p:
//   total_return  E_n / E_0 - 1
//   cagr          (E_n / E_0)^(1 / years) - 1
//   volatility    the sample standard deviation of R, times sqrt(p)
//   sharpe        mean(R - f) / std(R - f) * sqrt(p) (sample std)
//   sortino       mean(R - f) / sqrt(mean(min(R - f, 0)^2)) * sqrt(p)
//   max_drawdown  min_t E_t / max_{s <= t} E_s - 1 (zero or negative)
//   calmar        cagr / |max_drawdown|
//   turnover      sum_t |position_t - position_{t-1}| / years: the share of
//                 the portfolio traded in a year (1 = all of it once), from the
//                 chosen positions (the rebalancing a held fraction such as 0.5
//                 needs as prices move is paid by the env but not counted here)
//   time_in_market the share of periods with a position above zero
// A statistic without a meaning (a Sharpe or Sortino ratio of a strategy whose
// returns are constant, such as all cash; a Calmar ratio without a drawdown)
// is NaN, which summary.json writes as null.

#include <nlohmann/json.hpp>
#include <vector>

#include "rl/random.hpp"

namespace rl {

struct Performance {
  double total_return = 0, cagr = 0, volatility = 0, sharpe = 0, sortino = 0;
  double max_drawdown = 0, calmar = 0, turnover = 0, time_in_market = 0;

  nlohmann::json to_json() const;
};

/// `equity` E_0..E_n (n >= 1, all > 0); `positions` the n positions held over
/// each period (position_t from t-1 to t; the one before the first is taken
/// as 0); `risk_free` the n per-period risk-free returns (empty: 0).
Performance performance(const std::vector<double>& equity, const std::vector<double>& positions,
                        const std::vector<double>& risk_free, int periods_per_year);

/// The annualised Sharpe ratio of per-period returns over risk-free ones.
double sharpe_ratio(const std::vector<double>& returns, const std::vector<double>& risk_free,
                    int periods_per_year);

struct SharpeDifference {
  double estimate = 0, low = 0, high = 0;  ///< a's Sharpe minus b's, 95 % interval
};

/// The Sharpe ratio of returns `a` minus that of `b` (the same periods), with
/// a 95 % percentile interval from the circular block bootstrap (Politis &
/// Romano 1992): `resamples` series of blocks of `block` consecutive periods,
/// drawn for both at once so their dependence is kept.
SharpeDifference sharpe_difference(const std::vector<double>& a, const std::vector<double>& b,
                                   const std::vector<double>& risk_free, int periods_per_year,
                                   int block, int resamples, Rng& rng);

}  // namespace rl
