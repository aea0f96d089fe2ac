#pragma once
// continuous_control's run as a library function (see apps/common/app.hpp).

#include "apps/common/app.hpp"

namespace rl::app::continuous_control {

/// Trains SAC, TD3 or DDPG as the request says (default config: sac_pendulum,
/// or <algo>_pendulum for --algo) on an env with Box actions and writes the
/// run folder.
nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::continuous_control
