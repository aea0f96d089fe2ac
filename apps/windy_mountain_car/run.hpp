#pragma once
// windy_mountain_car's run as a library function (see apps/common/app.hpp).
// Each run (or sweep point) trains in seconds, so it keeps its own short loop
// and its own scoring against the random and heuristic drivers, rather than
// rl::TrainingRun's checkpoints; `sweep: true` trains at every wind strength.

#include "apps/common/app.hpp"

namespace rl::app::windy_mountain_car {

nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::windy_mountain_car
