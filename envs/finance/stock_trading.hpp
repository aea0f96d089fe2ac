#pragma once
// StockTrading-v0: a market replayed from a price series (envs/finance/
// market_data.hpp; by default the S&P 500 by month since 1871), where the
// agent chooses how much of its portfolio to hold in the index.
//
// Execution: the decision taken at the close of period t is filled at that
// close, paying cost (a share of the traded value, |new - old position| x
// equity) plus fixed_fee when the position changes, and the portfolio then
// earns position x r_{t+1}, the index's total return from t to t+1 (dividends
// included where the file has them); cash earns nothing. The reward is the
// log of the portfolio's growth net of costs, minus risk_penalty x (position x
// r_{t+1})^2.
//
// Observation at t, from prices up to t only (a test changes every row after t
// and checks that nothing up to t moves): log returns over 1, 3, 6 and 12
// periods, the distance from the 10-period moving average (P_t / MA_t - 1),
// the trailing volatility (standard deviation of the last 12 one-period log
// returns), and the current position. The market features are divided by the
// scale a typical index has (a volatility of 18 % a year: sigma per period
// times the square root of the horizon), so each is of order one whatever the
// data's frequency. Features are computed once, when the env is built.
//
// Episodes: window periods from a start drawn uniformly (from the reset's
// seed) among those that leave room, in the date range [start, end] of the
// pool; window 0 plays the whole range from its first period with 12 periods
// of history. Actions: "discrete" positions {0, 0.5, 1} (Discrete(3)), or
// "box" a position in [0, 1] (clipped). The episode terminates when the range
// or the window ends, or when fees leave the portfolio at nothing. Equity
// starts at 1.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "envs/finance/market_data.hpp"
#include "rl/env.hpp"
#include "rl/random.hpp"

namespace rl {

struct StockTradingParams {
  std::string data;  ///< a CSV file; empty: the shipped S&P 500 monthly file
  std::optional<Date> start, end;
  int window = 0;  ///< periods per episode; 0: the whole range
  double cost = 0.001;
  double fixed_fee = 0.0;  ///< per trade, in units of the starting equity (1)
  double risk_penalty = 0.0;
  bool box_positions = false;  ///< a Box position in [0, 1] rather than {0, 0.5, 1}

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// The market features of every period of `series` (rows: periods; columns:
/// log returns over 1, 3, 6, 12 periods, distance from the 10-period mean,
/// trailing volatility), scaled as the header says; rows before 12 periods of
/// history are NaN.
Eigen::MatrixXd market_features(const MarketSeries& series);

/// The shipped S&P 500 monthly file.
std::string default_market_data();

/// The positions Discrete(3) actions take.
inline constexpr double kDiscretePositions[] = {0.0, 0.5, 1.0};

template <class Act>
class StockTrading final : public Env<Eigen::VectorXf, Act> {
 public:
  static constexpr int kFeatures = 7;
  static constexpr int kHistory = 12;  ///< periods of history the features need

  explicit StockTrading(StockTradingParams params, MarketSeries series);

  const MarketSeries& series() const { return series_; }
  /// The period the next decision is taken at.
  std::size_t period() const { return t_; }
  double position() const { return position_; }
  double equity() const { return equity_; }
  /// The first and last period of the current episode.
  std::size_t first_period() const { return first_; }
  std::size_t last_period() const { return last_; }

  /// [period, position, equity].
  std::vector<double> state() const override;
  void set_state(const std::vector<double>& state) override;
  /// The episode's prices as a chart (envs/finance/trading_chart.hpp): the
  /// date, the position and the equity. Throws ResetNeeded before a reset.
  RgbFrame render() const override;

 protected:
  void do_reset(std::optional<std::uint64_t> seed, Eigen::Ref<Eigen::VectorXf> out) override;
  StepStatus do_step(const Act& action, Eigen::Ref<Eigen::VectorXf> out) override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  double target_position(const Act& action) const;
  void observe(Eigen::Ref<Eigen::VectorXf> out) const;

  StockTradingParams params_;
  MarketSeries series_;
  Eigen::MatrixXd features_;
  std::size_t pool_first_ = 0;  ///< the first period with enough history
  std::size_t pool_last_ = 0;   ///< the last period of the range
  std::size_t t_ = 0, first_ = 0, last_ = 0;
  double position_ = 0, equity_ = 1;
  Rng rng_;
  bool seeded_ = false;
};

}  // namespace rl
