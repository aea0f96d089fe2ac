#include "envs/finance/stock_trading.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "envs/finance/trading_chart.hpp"
#include "rl/serialize.hpp"

namespace rl {
namespace {

constexpr double kAnnualVolatility = 0.18;  ///< a typical index's, for the features' scale
constexpr int kMovingAverage = 10;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Box observation_box() {
  const float inf = std::numeric_limits<float>::infinity();
  Eigen::VectorXf low = Eigen::VectorXf::Constant(7, -inf);
  Eigen::VectorXf high = Eigen::VectorXf::Constant(7, inf);
  low[5] = 0, low[6] = 0, high[6] = 1;  // volatility >= 0; position in [0, 1]
  return Box(low, high);
}

template <class Act>
Space action_space();
template <>
Space action_space<int>() {
  return Discrete(3);
}
template <>
Space action_space<Eigen::VectorXf>() {
  return Box(1, 0.0f, 1.0f);
}

}  // namespace

std::string default_market_data() {
  return std::string(RL_MARKET_DATA_DIR) + "/sp500-monthly-shiller.csv";
}

void StockTradingParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("StockTrading-v0: " + what);
  };
  require(window >= 0, fmt::format("window must be >= 0, got {}", window));
  require(cost >= 0 && cost < 1, fmt::format("cost must be in [0, 1), got {}", cost));
  require(fixed_fee >= 0 && fixed_fee < 1,
          fmt::format("fixed_fee must be in [0, 1), got {}", fixed_fee));
  require(risk_penalty >= 0 && std::isfinite(risk_penalty),
          fmt::format("risk_penalty must be finite and >= 0, got {}", risk_penalty));
  require(
      !(start && end && *end < *start),
      fmt::format("start {} is after end {}", start ? start->text() : "", end ? end->text() : ""));
}

Eigen::MatrixXd market_features(const MarketSeries& series) {
  const auto n = static_cast<Eigen::Index>(series.size());
  Eigen::MatrixXd features = Eigen::MatrixXd::Constant(n, 6, kNan);
  const double sigma = kAnnualVolatility / std::sqrt(series.periods_per_year());
  // Log growth of the total-return index: log_index[t] = sum of log(1 + r_s), s <= t.
  std::vector<double> log_index(series.size(), 0.0);
  for (std::size_t t = 1; t < series.size(); ++t) {
    log_index[t] = log_index[t - 1] + std::log1p(series.total_return(t));
  }
  for (Eigen::Index t = StockTrading<int>::kHistory; t < n; ++t) {
    const auto at = static_cast<std::size_t>(t);
    int column = 0;
    for (int horizon : {1, 3, 6, 12}) {
      features(t, column++) = (log_index[at] - log_index[at - static_cast<std::size_t>(horizon)]) /
                              (sigma * std::sqrt(horizon));
    }
    double mean = 0;
    for (int k = 0; k < kMovingAverage; ++k)
      mean += series.prices[at - static_cast<std::size_t>(k)];
    mean /= kMovingAverage;
    features(t, column++) =
        (series.prices[at] / mean - 1) / (sigma * std::sqrt(kMovingAverage / 2.0));
    double sum = 0, squares = 0;
    for (int k = 0; k < StockTrading<int>::kHistory; ++k) {
      const double r = log_index[at - static_cast<std::size_t>(k)] -
                       log_index[at - static_cast<std::size_t>(k) - 1];
      sum += r, squares += r * r;
    }
    const double m = sum / StockTrading<int>::kHistory;
    const double variance = std::max(0.0, squares / StockTrading<int>::kHistory - m * m) *
                            StockTrading<int>::kHistory / (StockTrading<int>::kHistory - 1);
    features(t, column) = std::sqrt(variance) / sigma;
  }
  return features;
}

template <class Act>
StockTrading<Act>::StockTrading(StockTradingParams params, MarketSeries series)
    : Env<Eigen::VectorXf, Act>("StockTrading-v0", observation_box(), action_space<Act>()),
      params_(std::move(params)),
      series_(std::move(series)) {
  params_.validate();
  features_ = market_features(series_);
  // The pool: periods in [start, end] with enough history, and a next period.
  std::size_t first = series_.size(), last = 0;
  for (std::size_t t = kHistory; t < series_.size(); ++t) {
    if ((params_.start && series_.dates[t] < *params_.start) ||
        (params_.end && *params_.end < series_.dates[t]))
      continue;
    first = std::min(first, t);
    last = std::max(last, t);
  }
  if (first >= series_.size() || last <= first) {
    throw std::invalid_argument(fmt::format(
        "StockTrading-v0: {} has fewer than two periods from {} to {} after the {} periods of "
        "history the features need",
        series_.source, params_.start ? params_.start->text() : "its start",
        params_.end ? params_.end->text() : "its end", kHistory));
  }
  if (params_.window > 0 && static_cast<std::size_t>(params_.window) > last - first) {
    throw std::invalid_argument(fmt::format(
        "StockTrading-v0: window {} is longer than the {} periods from {} to {}", params_.window,
        last - first, series_.dates[first].text(), series_.dates[last].text()));
  }
  pool_first_ = first;
  pool_last_ = last;
  first_ = t_ = first;
  last_ = last;
}

template <class Act>
void StockTrading<Act>::do_reset(std::optional<std::uint64_t> seed,
                                 Eigen::Ref<Eigen::VectorXf> out) {
  if (seed || !seeded_) rng_.seed(seed ? *seed : entropy_seed()), seeded_ = true;
  if (params_.window == 0) {
    first_ = pool_first_, last_ = pool_last_;
  } else {
    const auto window = static_cast<std::size_t>(params_.window);
    const auto starts = static_cast<int>(pool_last_ - window - pool_first_ + 1);
    first_ = pool_first_ + static_cast<std::size_t>(uniform_int(rng_, starts));
    last_ = first_ + window;
  }
  t_ = first_;
  position_ = 0;
  equity_ = 1;
  observe(out);
}

template <class Act>
double StockTrading<Act>::target_position(const Act& action) const {
  if constexpr (std::is_same_v<Act, int>) {
    return kDiscretePositions[action];
  } else {
    return std::clamp(static_cast<double>(action[0]), 0.0, 1.0);
  }
}

template <class Act>
StepStatus StockTrading<Act>::do_step(const Act& action, Eigen::Ref<Eigen::VectorXf> out) {
  const double target = target_position(action);
  const double traded = std::abs(target - position_);
  double paid = params_.cost * traded * equity_;
  if (traded > 0) paid += params_.fixed_fee;
  const double before = equity_;
  const double invested = std::max(equity_ - paid, 0.0);
  const double market = series_.total_return(t_ + 1);
  equity_ = invested * (1 + target * market);
  // The position drifts with the market until the next decision.
  const double held = invested * target * (1 + market);
  position_ = equity_ > 0 ? std::clamp(held / equity_, 0.0, 1.0) : 0.0;
  ++t_;
  StepStatus status;
  const double exposure = target * market;
  // A portfolio that fees leave at nothing is ruined: the episode ends, with
  // the log growth floored (1e-12 of what it had) rather than minus infinity.
  const bool ruined = equity_ <= before * 1e-12;
  status.reward = std::log(std::max(equity_, before * 1e-12) / before) -
                  params_.risk_penalty * exposure * exposure;
  status.terminated = t_ >= last_ || ruined;
  observe(out);
  return status;
}

template <class Act>
void StockTrading<Act>::observe(Eigen::Ref<Eigen::VectorXf> out) const {
  for (int k = 0; k < 6; ++k)
    out[k] = static_cast<float>(features_(static_cast<Eigen::Index>(t_), k));
  out[6] = static_cast<float>(position_);
}

template <class Act>
RgbFrame StockTrading<Act>::render() const {
  if (!seeded_) throw ResetNeeded(this->name() + ": render() before the first reset()");
  TradingChart chart;
  chart.prices.assign(series_.prices.begin() + static_cast<std::ptrdiff_t>(first_),
                      series_.prices.begin() + static_cast<std::ptrdiff_t>(last_) + 1);
  chart.now = t_ - first_;
  chart.invested = position_;
  chart.caption = fmt::format("{}: position {:.2f}, equity {:.3f}", series_.dates[t_].text(),
                              position_, equity_);
  chart.first_label = series_.dates[first_].text();
  chart.last_label = series_.dates[last_].text();
  return draw_trading_chart(chart);
}

template <class Act>
std::vector<double> StockTrading<Act>::state() const {
  return {static_cast<double>(t_), position_, equity_};
}

template <class Act>
void StockTrading<Act>::set_state(const std::vector<double>& state) {
  if (state.size() != 3) {
    throw std::invalid_argument(fmt::format(
        "{}: state is [period, position, equity], got {} values", this->name(), state.size()));
  }
  const double t = state[0];
  if (!(t >= static_cast<double>(first_) && t < static_cast<double>(last_) && t == std::floor(t))) {
    throw std::invalid_argument(
        fmt::format("{}: period must be a whole number in [{}, {})", this->name(), first_, last_));
  }
  if (!(state[1] >= 0 && state[1] <= 1) || !(state[2] > 0 && std::isfinite(state[2]))) {
    throw std::invalid_argument(this->name() +
                                ": position must be in [0, 1] and equity finite and > 0");
  }
  t_ = static_cast<std::size_t>(t);
  position_ = state[1];
  equity_ = state[2];
}

template <class Act>
void StockTrading<Act>::save_state(std::ostream& out) const {
  out << "stock_trading " << t_ << ' ' << first_ << ' ' << last_ << ' ';
  write_exact(out, position_);
  write_exact(out, equity_);
  out << seeded_ << ' ' << rng_ << '\n';
}

template <class Act>
void StockTrading<Act>::load_state(std::istream& in) {
  std::string tag;
  in >> tag >> t_ >> first_ >> last_;
  position_ = read_exact(in);
  equity_ = read_exact(in);
  in >> seeded_ >> rng_;
  if (!in || tag != "stock_trading" || last_ >= series_.size() || t_ > last_) {
    throw std::runtime_error(this->name() + ": malformed saved state");
  }
}

template class StockTrading<int>;
template class StockTrading<Eigen::VectorXf>;

}  // namespace rl
