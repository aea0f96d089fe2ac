#pragma once
// Every training app's run, by the app's name, for programs that run trials
// in-process (the hyperparameter study):
//
//   RunRequest request;
//   request.options.sets = {"total_steps=20000"};
//   request.options.out = "trials/0";
//   request.quiet = true;
//   const nlohmann::json summary = find_app_run("cartpole_dqn")(request);

#include <filesystem>
#include <string>
#include <vector>

#include "apps/common/app.hpp"

namespace rl::app {

/// The run of app `name`; throws std::invalid_argument naming the known ones.
const AppRun& find_app_run(const std::string& name);
/// The names of the apps whose runs are here.
std::vector<std::string> app_run_names();

/// The finished summary of the run `request` asks of app `name`, whatever its
/// folder (request.options.out) already holds: a finished run's summary.json
/// is read back; an interrupted run is resumed if it can be (resumable_run),
/// or else run again from its start (the same seed gives the same numbers);
/// anything else is run. May return an interrupted run's summary so
/// far again ("interrupted": true), if interrupted anew.
nlohmann::json run_or_resume(const std::string& name, RunRequest request);

}  // namespace rl::app
