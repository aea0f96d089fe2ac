#include "envs/finance/workshop_stock_trading.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "envs/finance/trading_chart.hpp"
#include "rl/random.hpp"
#include "rl/serialize.hpp"

namespace rl {
namespace {

Box observation_box() {
  const float inf = std::numeric_limits<float>::infinity();
  Eigen::VectorXf low(4), high(4);
  low << 0, 0, 0, -1;
  high << inf, inf, inf, inf;
  return Box(low, high);
}

}  // namespace

void WorkshopStockTradingParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("WorkshopStockTrading-v0: " + what);
  };
  require(initial_balance >= 0 && std::isfinite(initial_balance),
          fmt::format("initial_balance must be finite and >= 0, got {}", initial_balance));
  require(transaction_cost >= 0 && transaction_cost < 1,
          fmt::format("transaction_cost must be in [0, 1), got {}", transaction_cost));
  require(n_steps >= 2, fmt::format("n_steps must be at least 2, got {}", n_steps));
  require(start_price > 0 && std::isfinite(start_price),
          fmt::format("start_price must be finite and > 0, got {}", start_price));
  require(std::isfinite(drift), "drift must be finite");
  require(volatility >= 0 && std::isfinite(volatility),
          fmt::format("volatility must be finite and >= 0, got {}", volatility));
  require(price_floor > 0 && std::isfinite(price_floor),
          fmt::format("price_floor must be finite and > 0, got {}", price_floor));
  require(std::isfinite(hold_bonus) && std::isfinite(trend_threshold),
          "hold_bonus and trend_threshold must be finite");
  require(trend_window >= 1, fmt::format("trend_window must be at least 1, got {}", trend_window));
}

std::vector<double> workshop_price_path(const WorkshopStockTradingParams& params,
                                        numpy::RandomState& rng) {
  std::vector<double> prices{params.start_price};
  prices.reserve(static_cast<std::size_t>(params.n_steps));
  for (int i = 0; i + 1 < params.n_steps; ++i) {
    const double change = rng.normal(params.drift, params.volatility);
    prices.push_back(std::max(prices.back() * (1 + change), params.price_floor));
  }
  return prices;
}

WorkshopStockTrading::WorkshopStockTrading(WorkshopStockTradingParams params)
    : Env("WorkshopStockTrading-v0", observation_box(), Discrete(3)), params_(params) {
  params_.validate();
  numpy::RandomState rng(params_.path_seed);
  prices_ = workshop_price_path(params_, rng);
  balance_ = params_.initial_balance;
}

RgbFrame WorkshopStockTrading::render() const {
  TradingChart chart;
  chart.prices = prices_;
  chart.now = static_cast<std::size_t>(step_);
  const double value = portfolio_value();
  chart.invested = value > 0 ? static_cast<double>(shares_) * prices_[chart.now] / value : 0;
  chart.caption = fmt::format("step {}: {} shares, portfolio ${:.0f}", step_, shares_, value);
  chart.first_label = "step 0";
  chart.last_label = fmt::format("step {}", prices_.size() - 1);
  return draw_trading_chart(chart);
}

double WorkshopStockTrading::portfolio_value() const {
  return balance_ + static_cast<double>(shares_) * prices_[static_cast<std::size_t>(step_)];
}

double WorkshopStockTrading::trend() const {
  if (step_ < params_.trend_window) return 0.0;
  const double before = prices_[static_cast<std::size_t>(step_ - params_.trend_window)];
  return (prices_[static_cast<std::size_t>(step_)] - before) / before;
}

void WorkshopStockTrading::observe(Eigen::Ref<Eigen::VectorXf> out) const {
  out << static_cast<float>(prices_[static_cast<std::size_t>(step_)]), static_cast<float>(balance_),
      static_cast<float>(shares_), static_cast<float>(trend());
}

void WorkshopStockTrading::do_reset(std::optional<std::uint64_t> seed,
                                    Eigen::Ref<Eigen::VectorXf> out) {
  if (params_.fresh_paths) {
    // numpy's RandomState takes 32-bit seeds: seeds s and s + 2^32 give one path.
    if (seed || !paths_) {
      paths_.emplace(static_cast<std::uint32_t>(seed ? *seed : entropy_seed()));
    }
    prices_ = workshop_price_path(params_, *paths_);
  }
  step_ = 0;
  balance_ = params_.initial_balance;
  shares_ = 0;
  observe(out);
}

StepStatus WorkshopStockTrading::do_step(const int& action, Eigen::Ref<Eigen::VectorXf> out) {
  const double price = prices_[static_cast<std::size_t>(step_)];
  const double value_before = portfolio_value();
  const double cost = params_.transaction_cost;
  if (action == kBuy) {
    // Python's int() truncates toward zero; the quotient is never negative.
    const auto affordable = static_cast<std::int64_t>(balance_ / (price * (1 + cost)));
    if (affordable > 0) {
      balance_ -= static_cast<double>(affordable) * price * (1 + cost);
      shares_ += affordable;
    }
  } else if (action == kSell && shares_ > 0) {
    balance_ += static_cast<double>(shares_) * price * (1 - cost);
    shares_ = 0;
  }
  ++step_;
  const bool done = step_ >= params_.n_steps - 1;
  StepStatus status;
  status.reward = portfolio_value() - value_before;
  observe(out);
  // The workshop compares the float32 observation's trend with 0.01.
  if (action == kHold && static_cast<double>(out[3]) > params_.trend_threshold) {
    status.reward += params_.hold_bonus;
  }
  status.terminated = done;
  return status;
}

std::vector<double> WorkshopStockTrading::state() const {
  return {static_cast<double>(step_), balance_, static_cast<double>(shares_)};
}

void WorkshopStockTrading::set_state(const std::vector<double>& state) {
  if (state.size() != 3) {
    throw std::invalid_argument(
        fmt::format("{}: state is [step, balance, shares], got {} values", name(), state.size()));
  }
  const double step = state[0], shares = state[2];
  if (!(step >= 0 && step < params_.n_steps - 1 && step == std::floor(step))) {
    throw std::invalid_argument(fmt::format("{}: step must be a whole number in [0, {}), got {}",
                                            name(), params_.n_steps - 1, step));
  }
  if (!(state[1] >= 0 && std::isfinite(state[1]))) {
    throw std::invalid_argument(fmt::format("{}: balance must be finite and >= 0", name()));
  }
  if (!(shares >= 0 && shares == std::floor(shares) && shares < 9e15)) {
    throw std::invalid_argument(fmt::format("{}: shares must be a whole number >= 0", name()));
  }
  step_ = static_cast<int>(step);
  balance_ = state[1];
  shares_ = static_cast<std::int64_t>(shares);
}

void WorkshopStockTrading::save_state(std::ostream& out) const {
  out << "workshop_stock_trading " << step_ << ' ' << shares_ << ' ';
  write_exact(out, balance_);
  out << prices_.size() << ' ';
  for (double price : prices_) write_exact(out, price);
  out << (paths_ ? 1 : 0) << ' ';
  if (paths_) paths_->save(out);
  out << '\n';
}

void WorkshopStockTrading::load_state(std::istream& in) {
  std::string tag;
  std::size_t count = 0;
  in >> tag >> step_ >> shares_;
  balance_ = read_exact(in);
  in >> count;
  if (!in || tag != "workshop_stock_trading" || count != prices_.size()) {
    throw std::runtime_error(name() + ": malformed saved state");
  }
  for (double& price : prices_) price = read_exact(in);
  int has_paths = 0;
  in >> has_paths;
  if (has_paths) {
    paths_.emplace(0);
    paths_->load(in);
  } else {
    paths_.reset();
  }
  if (!in) throw std::runtime_error(name() + ": malformed saved state");
}

}  // namespace rl
