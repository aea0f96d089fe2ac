#pragma once
// The walk-forward protocol on StockTrading-v0. For each test period (a
// fold), every agent is trained on everything before its validation period
// (an expanding window of random `window`-period episodes), its greedy checks
// and final evaluation play the validation period, which keeps the best
// policy of each run and then selects among the seeds; the test period is
// played by the selected policy and by every baseline, through the same env,
// at the same costs. Training and selection never see a test period.
//
// The periods of a fold share their boundary dates (a period's last decision
// date is the next one's first), so the returns of consecutive periods join
// without a gap or an overlap: training earns returns up to the validation
// start, validation up to the test start.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/stock_trading/run_config.hpp"
#include "envs/finance/backtest.hpp"

namespace rl::app::stock_trading {

struct Fold {
  std::string label;  ///< "1950s", or "2020-2026" for a period the file cuts short
  Date validation_start, test_start, test_end;
};

/// The folds of `config` on `series`; throws std::invalid_argument naming a
/// test year the data cannot serve (no test period, or too little training).
std::vector<Fold> make_folds(const RunConfig& config, const MarketSeries& series);

/// One agent's training run in one fold, with one seed.
struct TrainedPolicy {
  std::string algo;
  std::uint64_t seed = 0;
  double validation_log_growth = 0;      ///< the selection score (log of the period's growth)
  std::filesystem::path positions_file;  ///< positions.pt of the run
  std::int64_t env_steps = 0;
  double train_seconds = 0;
  Backtest test;  ///< the test period played by it
};

/// Everything a fold produced.
struct FoldResult {
  Fold fold;
  std::map<std::string, std::vector<TrainedPolicy>> runs;  ///< by algo, one per seed
  std::map<std::string, Backtest> baselines;               ///< by name
};

class WalkForward {
 public:
  /// `run_dir` holds a folder per fold, agent and seed (folds/1950s/dqn/seed-0);
  /// a run whose summary.json is there already is not trained again (resume).
  WalkForward(const RunConfig& config, std::filesystem::path run_dir, std::uint64_t seed,
              bool quiet);

  /// Trains, selects and backtests every fold; returns false if a run stopped
  /// on `stop_after` (as if killed: nothing reported yet).
  bool run(std::int64_t stop_after);

  const std::vector<FoldResult>& results() const { return results_; }
  /// Films the position policy `positions_file` trading the last fold's test
  /// period (one episode) into `folder`, after run(); what it wrote.
  RecordedVideos film_last_test(const std::filesystem::path& positions_file,
                                const std::filesystem::path& folder) const;
  const MarketSeries& series() const { return series_; }

 private:
  /// Trains (or reads back) one run and plays its policy on the test period;
  /// nullopt if it stopped on stop_after.
  std::optional<TrainedPolicy> train(const Fold& fold, const std::string& algo, std::uint64_t seed,
                                     std::int64_t stop_after);
  Kwargs fold_kwargs(const std::optional<Date>& start, const Date& end, int window,
                     const std::string& positions) const;
  Backtest play_test(const Fold& fold, const ObservationPolicy& policy, std::uint64_t seed) const;

  const RunConfig& config_;
  std::filesystem::path run_dir_;
  std::uint64_t seed_;
  bool quiet_;
  MarketSeries series_;
  std::vector<FoldResult> results_;
};

/// A StockTrading-v0 env with Box positions made from `kwargs` (a backtest's).
std::unique_ptr<StockTrading<Eigen::VectorXf>> make_backtest_env(const Kwargs& kwargs);

}  // namespace rl::app::stock_trading
