#pragma once
// frozen_lake's run as a library function (see apps/common/app.hpp). Tabular
// runs take well under a second, so it has its own short loop rather than
// rl::TrainingRun's checkpoints and checks; a request's eval_policy is a
// Q-table CSV.

#include "apps/common/app.hpp"

namespace rl::app::frozen_lake {

nlohmann::json run(const RunRequest& request);

const ShippedConfigs& shipped_configs();

}  // namespace rl::app::frozen_lake
