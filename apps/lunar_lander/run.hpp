#pragma once
// lunar_lander's run as a library function (see apps/common/app.hpp).

#include "apps/common/app.hpp"

namespace rl::app::lunar_lander {

/// Trains REINFORCE, A2C or PPO as the request says (default: request.algo's
/// shipped config, else ppo) and writes the run folder.
nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::lunar_lander
