#pragma once
// windy_mountain_car's run as a library function (see apps/common/app.hpp):
// a training run scored against the random and heuristic drivers; `sweep:
// true` trains one at every wind strength. Runs take seconds: no checkpoints.

#include "apps/common/app.hpp"

namespace rl::app::windy_mountain_car {

nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::windy_mountain_car
