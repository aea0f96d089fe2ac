#pragma once
// WorkshopStockTrading-v0: the workshop's StockTradingEnv (exercise 6), its
// rules exactly, every constant a keyword.
//
// Prices: start_price (100), then each one is the last times 1 + N(drift
// 0.001, volatility 0.02), floored at price_floor ($1): n_steps (1,000) prices
// drawn from numpy's legacy generator seeded path_seed (the workshop calls
// np.random.seed(42)), so path 42 is the workshop's path bit for bit. Every
// episode replays that path, as the workshop's env does (its reset's seed
// changes nothing). With fresh_paths=true, reset(seed) instead draws a new
// path from numpy's RandomState(seed mod 2^32), and reset() without a seed the
// next path of the same stream: a policy that only memorised path 42 shows it.
//
// Each step at t, with price p_t and portfolio value v = balance + shares p_t:
//   0 Hold: nothing;
//   1 Buy:  n = int(balance / (p_t (1 + cost))) shares, if n > 0, paying
//           n p_t (1 + cost);
//   2 Sell: every share, for shares p_t (1 - cost), if any.
// Then t advances; the reward is balance + shares p_{t+1} - v, plus hold_bonus
// (1.0) when the action was Hold and the new observation's trend, as float32,
// is above trend_threshold (0.01), whether or not shares are held. The episode
// terminates once t reaches n_steps - 1: 999 steps from t = 0.
// Observation (float32): [price, balance, shares, trend], trend the relative
// price change over trend_window (5) steps, 0 for t < 5. The workshop declares
// its bounds as [0, 0, 0, -1] to [200, 100000, 1000, 1], which its own path
// leaves (its prices reach 379.8); the space here is [0, inf) x3 x [-1, inf).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "rl/env.hpp"
#include "rl/numpy/random_state.hpp"

namespace rl {

struct WorkshopStockTradingParams {
  double initial_balance = 10000;
  double transaction_cost = 0.001;  ///< a share of every trade's value
  int n_steps = 1000;               ///< prices in a path
  double start_price = 100;
  double drift = 0.001;      ///< mean of a step's relative change
  double volatility = 0.02;  ///< its standard deviation
  double price_floor = 1.0;
  double hold_bonus = 1.0;
  double trend_threshold = 0.01;
  int trend_window = 5;
  std::uint32_t path_seed = 42;
  bool fresh_paths = false;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// A price path by the workshop's rule, drawn from `rng`.
std::vector<double> workshop_price_path(const WorkshopStockTradingParams& params,
                                        numpy::RandomState& rng);

class WorkshopStockTrading final : public Env<Eigen::VectorXf, int> {
 public:
  enum Action { kHold = 0, kBuy = 1, kSell = 2 };

  explicit WorkshopStockTrading(WorkshopStockTradingParams params = {});

  const WorkshopStockTradingParams& params() const { return params_; }
  /// The path of the current episode (the fixed one before the first reset).
  const std::vector<double>& prices() const { return prices_; }
  int current_step() const { return step_; }
  double balance() const { return balance_; }
  std::int64_t shares() const { return shares_; }
  /// balance + shares * price now.
  double portfolio_value() const;

  /// [step, balance, shares].
  std::vector<double> state() const override;
  void set_state(const std::vector<double>& state) override;
  /// The path as a chart (envs/finance/trading_chart.hpp): the step, the
  /// shares held and the portfolio's value.
  RgbFrame render() const override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  double trend() const;
  void observe(Eigen::Ref<Eigen::VectorXf> out) const;

  WorkshopStockTradingParams params_;
  std::vector<double> prices_;
  std::optional<numpy::RandomState> paths_;  ///< fresh_paths' stream, once reset
  int step_ = 0;
  double balance_ = 0;
  std::int64_t shares_ = 0;
};

}  // namespace rl
