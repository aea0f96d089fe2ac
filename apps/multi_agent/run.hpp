#pragma once
// multi_agent's run as a library function (see apps/common/app.hpp).

#include "apps/common/app.hpp"

namespace rl::app::multi_agent {

/// Trains independent Q-learners on CoopGoal-v0 with the team reward and with
/// individual rewards, over several seeds, and compares what they learn.
nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::multi_agent
