// Registry entry for the workshop's trading env, WorkshopStockTrading-v0
// (exercise 6); no Gymnasium twin, no episode limit beyond its own end.

#include <memory>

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
}

}  // namespace rl
