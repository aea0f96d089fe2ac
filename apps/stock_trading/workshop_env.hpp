#pragma once
// stock_trading --env WorkshopStockTrading-v0: the workshop's own exercise 6.
//
// DQN learns on the workshop's fixed path (numpy seed 42), as the workshop
// sets it up, from observations scaled to order one (price / start price,
// cash / starting cash, shares x start price / starting cash, trend x 20);
// policy.pt applies the same factors itself, so it takes the env's raw
// observations. The trained policy is then played, beside the workshop's
// random agent, buy-and-hold (buy on the first step, then hold) and cash
// (never buy), on path 42 and on fresh synthetic paths drawn by the same rule
// from other seeds: a policy that only memorised path 42 shows it there.
//
// It also measures what the Hold bonus teaches: the bonus pays 1 whenever the
// action is Hold while the trend is above 0.01, whether or not shares are
// held, so a policy that never buys collects it too, with no profit at all.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/common/app.hpp"
#include "apps/stock_trading/run_config.hpp"

namespace rl::app::stock_trading {

/// Trains, evaluates and returns summary.json's content (the training run's
/// own keys, and path_42, fresh_paths, hold_bonus and finding).
nlohmann::json workshop_env_run(const RunConfig& config, const RunRequest& request,
                                const std::filesystem::path& run_dir);

}  // namespace rl::app::stock_trading
