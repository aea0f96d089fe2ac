#pragma once
// Every training app's run, by the app's name, for programs that run trials
// in-process (the hyperparameter study):
//
//   RunRequest request;
//   request.options.sets = {"total_steps=20000"};
//   request.options.out = "trials/0";
//   request.quiet = true;
//   const nlohmann::json summary = find_app_run("cartpole_dqn")(request);

#include <string>
#include <vector>

#include "apps/common/app.hpp"

namespace rl::app {

/// The run of app `name`; throws std::invalid_argument naming the known ones.
const AppRun& find_app_run(const std::string& name);
/// The names of the apps whose runs are here.
std::vector<std::string> app_run_names();

}  // namespace rl::app
