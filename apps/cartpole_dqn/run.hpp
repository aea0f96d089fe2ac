#pragma once
// cartpole_dqn's run as a library function (see apps/common/app.hpp).

#include "apps/common/app.hpp"

namespace rl::app::cartpole_dqn {

/// Trains DQN as the request says (default config: tuned) and writes the run
/// folder; with eval_policy, evaluates that TorchScript file instead.
nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::cartpole_dqn
