// Registry entries for the finance family: the workshop's trading env,
// WorkshopStockTrading-v0 (exercise 6), and StockTrading-v0, a market replayed
// from a price file. Neither has a Gymnasium twin or an episode limit beyond
// its own end.

#include <memory>

#include "envs/finance/stock_trading.hpp"
#include "envs/finance/workshop_stock_trading.hpp"
#include "envs/registry_entries.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_workshop_stock_trading(const KwargReader& kw) {
  WorkshopStockTradingParams params;
  params.initial_balance = kw.number("initial_balance", params.initial_balance);
  params.transaction_cost = kw.number("transaction_cost", params.transaction_cost);
  params.n_steps = kw.integer("n_steps", params.n_steps);
  params.start_price = kw.number("start_price", params.start_price);
  params.drift = kw.number("drift", params.drift);
  params.volatility = kw.number("volatility", params.volatility);
  params.price_floor = kw.number("price_floor", params.price_floor);
  params.hold_bonus = kw.number("hold_bonus", params.hold_bonus);
  params.trend_threshold = kw.number("trend_threshold", params.trend_threshold);
  params.trend_window = kw.integer("trend_window", params.trend_window);
  const int path_seed = kw.integer("path_seed", static_cast<int>(params.path_seed));
  if (path_seed < 0) kw.fail("path_seed", "must be >= 0");
  params.path_seed = static_cast<std::uint32_t>(path_seed);
  params.fresh_paths = kw.boolean("fresh_paths", params.fresh_paths);
  return std::make_unique<WorkshopStockTrading>(params);  // validates, naming the env
}

std::optional<Date> date_keyword(const KwargReader& kw, const std::string& key) {
  const std::string text = kw.text(key, "");
  if (text.empty()) return std::nullopt;
  try {
    return parse_date(text);
  } catch (const std::invalid_argument& error) {
    kw.fail(key, error.what());
  }
}

std::unique_ptr<AnyEnv> build_stock_trading(const KwargReader& kw) {
  StockTradingParams params;
  params.data = kw.text("data", "");
  params.start = date_keyword(kw, "start");
  params.end = date_keyword(kw, "end");
  params.window = kw.integer("window", params.window);
  params.cost = kw.number("cost", params.cost);
  params.fixed_fee = kw.number("fixed_fee", params.fixed_fee);
  params.risk_penalty = kw.number("risk_penalty", params.risk_penalty);
  const std::string positions = kw.text("positions", "discrete");
  if (positions != "discrete" && positions != "box") {
    kw.fail("positions", "is not one of discrete, box");
  }
  params.box_positions = positions == "box";
  params.validate();
  MarketSeries series;
  try {
    series = load_market_csv(params.data.empty() ? default_market_data() : params.data);
  } catch (const MarketDataError& error) {
    throw std::invalid_argument(std::string("StockTrading-v0: ") + error.what());
  }
  if (params.box_positions) {
    return std::make_unique<StockTrading<Eigen::VectorXf>>(params, std::move(series));
  }
  return std::make_unique<StockTrading<int>>(params, std::move(series));
}

std::unique_ptr<AnyEnv> limit_stock_trading(std::unique_ptr<AnyEnv> env, int steps) {
  if (dynamic_cast<StockTrading<Eigen::VectorXf>*>(env.get()) != nullptr) {
    return limit_env<Eigen::VectorXf, Eigen::VectorXf>(std::move(env), steps);
  }
  return limit_env<Eigen::VectorXf, int>(std::move(env), steps);
}

}  // namespace

void register_finance(std::vector<EnvSpec>& specs) {
  specs.push_back(
      {"WorkshopStockTrading-v0",
       "The workshop's stock trading: hold, buy all or sell all on a synthetic random walk",
       {{"initial_balance", "10000", "cash at the start"},
        {"transaction_cost", "0.001", "share of each trade's value paid"},
        {"n_steps", "1000", "prices in a path (the episode has one step fewer)"},
        {"start_price", "100", "the path's first price"},
        {"drift", "0.001", "mean relative price change per step"},
        {"volatility", "0.02", "standard deviation of the relative change"},
        {"price_floor", "1", "prices never fall below this"},
        {"hold_bonus", "1", "reward added for Hold while the trend is above the threshold"},
        {"trend_threshold", "0.01", "the trend above which Hold earns the bonus"},
        {"trend_window", "5", "steps over which the trend is measured"},
        {"path_seed", "42", "numpy's np.random.seed for the fixed path"},
        {"fresh_paths", "false",
         "true: reset(seed) draws a new path from numpy's RandomState(seed)"}},
       {},
       std::nullopt,
       std::nullopt,
       build_workshop_stock_trading,
       limit_env<Eigen::VectorXf, int>});
  specs.push_back(
      {"StockTrading-v0",
       "Hold a share of the portfolio in an index replayed from a price file",
       {{"data", "",
         "a CSV file (Shiller's monthly layout or Date,...,Adj Close,Volume); "
         "empty: the shipped S&P 500 monthly file"},
        {"start", "", "first date of the episode pool (YYYY-MM-DD); empty: the file's"},
        {"end", "", "last date of the episode pool; empty: the file's"},
        {"window", "0", "periods per episode, from a random start; 0: the whole range"},
        {"cost", "0.001", "share of the traded value paid"},
        {"fixed_fee", "0", "paid per trade, in units of the starting equity"},
        {"risk_penalty", "0", "subtracted times the squared market return of the position"},
        {"positions", "discrete", "discrete: {0, 0.5, 1} of the portfolio; box: [0, 1]"}},
       {},
       std::nullopt,
       std::nullopt,
       build_stock_trading,
       limit_stock_trading});
}

}  // namespace rl
