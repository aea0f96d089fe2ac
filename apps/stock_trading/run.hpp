#pragma once
// stock_trading's run as a library function (see apps/common/app.hpp).

#include "apps/common/app.hpp"

namespace rl::app::stock_trading {

/// The walk-forward on StockTrading-v0 (default), DQN on the workshop's env
/// (--env WorkshopStockTrading-v0), or with request.eval_policy a backtest of
/// a saved position policy on the period --kw data/start/end name.
nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::stock_trading
