#pragma once
// Backtests on StockTrading-v0: a strategy is played through the env itself,
// so the agent and every baseline face exactly the same periods, fills and
// costs. A strategy sees the series up to the decision's period only.
//
// The baselines (each a position in [0, 1] chosen at the close of period t):
//   buy_and_hold   1 always
//   cash           0 always
//   random         uniform on {0, 0.5, 1} each period (the discrete agent's choices)
//   ma_10          1 while P_t is above its 10-period mean, else 0 (Faber 2007's
//                  timing rule, on monthly data)
//   momentum_12_1  1 while the total return from t - 12 to t - 1 is positive
//                  (skipping the last period), else 0
//
// The risk-free return of a period is the file's Long Interest Rate (percent a
// year) at its start, divided by 100 and by the periods in a year; a month the
// file has no rate for takes the last known one (the S&P 500 file's last 33
// months). A daily file has no rate: its risk-free return is 0.

#include <functional>
#include <string>
#include <vector>

#include "envs/finance/performance.hpp"
#include "envs/finance/stock_trading.hpp"
#include "rl/render/record_video.hpp"

namespace rl {

/// A strategy: the position to hold from period t to t + 1, given the series
/// (read only up to t), t, and a generator for those that draw.
using PositionRule = std::function<double(const MarketSeries& series, std::size_t t, Rng& rng)>;

struct Baseline {
  std::string name;
  PositionRule rule;
};

/// buy_and_hold, cash, random, ma_10, momentum_12_1, in that order.
const std::vector<Baseline>& trading_baselines();

/// One played episode, period by period.
struct Backtest {
  std::vector<Date> dates;        ///< first .. last period of the episode
  std::vector<double> equity;     ///< at each date, starting at 1
  std::vector<double> positions;  ///< held over each period (one fewer than dates)
  std::vector<double> risk_free;  ///< per period, as the header says
  Performance performance;
};

/// The risk-free return of each period from t - 1 to t, t = first + 1 .. last.
std::vector<double> risk_free_returns(const MarketSeries& series, std::size_t first,
                                      std::size_t last);

/// Resets `env` with `seed` and plays `rule` to the episode's end.
Backtest run_backtest(StockTrading<Eigen::VectorXf>& env, const PositionRule& rule,
                      std::uint64_t seed);

/// A policy: the position to hold, given the env's observation (which holds
/// the past only).
using ObservationPolicy = std::function<double(const Eigen::VectorXf& observation)>;

/// Resets `env` with `seed` and plays `policy` to the episode's end; with a
/// `recorder`, the episode is filmed too (rl/render/record_video.hpp).
Backtest run_backtest(StockTrading<Eigen::VectorXf>& env, const ObservationPolicy& policy,
                      std::uint64_t seed, EpisodeRecorder* recorder = nullptr);

}  // namespace rl
