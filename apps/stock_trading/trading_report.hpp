#pragma once
// What a backtest reports, for the walk-forward and for --eval-only alike:
// each strategy's test periods joined into one account (the equity carried
// from one period into the next), its statistics per period and over all,
// the agent's Sharpe ratio against buy-and-hold's with a block-bootstrap
// interval and a verdict in words, and the files: metrics.csv, trades.csv,
// equity.png (log scale, drawdown panel), position.png and folds.png.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "envs/finance/backtest.hpp"

namespace rl::app::stock_trading {

/// One test period and every strategy played on it (names as in metrics.csv:
/// "agent", the baselines, and whatever else the caller compares).
struct PeriodBacktests {
  std::string label;
  std::map<std::string, Backtest> strategies;
};

struct ReportOptions {
  std::string title;                      ///< "S&P 500 walk-forward, DQN and PPO"
  std::vector<std::string> headline;      ///< strategies given an object in summary.json
  std::vector<std::string> equity_lines;  ///< strategies drawn in equity.png
  std::vector<std::string> fold_bars;     ///< strategies in folds.png
  int bootstrap_block = 12;
  int bootstrap_resamples = 2000;
  std::uint64_t seed = 0;  ///< the bootstrap's
  bool plots = true;
};

/// `parts` joined end to start: each part's first date must be the previous
/// part's last; equity is carried over.
Backtest join_backtests(const std::vector<const Backtest*>& parts, int periods_per_year);

/// Writes metrics.csv, trades.csv and (with plots) the PNGs into `dir`; returns
/// summary.json's trading fields: test_start, test_end, an object per headline
/// strategy, folds, sharpe_vs_buy_and_hold, verdict.
nlohmann::json write_trading_report(const std::vector<PeriodBacktests>& periods,
                                    const MarketSeries& series, const ReportOptions& options,
                                    const std::filesystem::path& dir);

}  // namespace rl::app::stock_trading
