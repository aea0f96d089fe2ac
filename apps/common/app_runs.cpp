#include "apps/common/app_runs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "apps/cartpole_dqn/run.hpp"
#include "apps/continuous_control/run.hpp"
#include "apps/frozen_lake/run.hpp"
#include "apps/lunar_lander/run.hpp"
#include "apps/multi_agent/run.hpp"
#include "apps/stock_trading/run.hpp"
#include "apps/windy_mountain_car/run.hpp"
#include "rl/files.hpp"

namespace rl::app {
namespace {

const std::map<std::string, AppRun>& runs() {
  static const std::map<std::string, AppRun> table{
      {"cartpole_dqn", cartpole_dqn::run},
      {"continuous_control", continuous_control::run},
      {"frozen_lake", frozen_lake::run},
      {"lunar_lander", lunar_lander::run},
      {"multi_agent", multi_agent::run},
      {"stock_trading", stock_trading::run},
      {"windy_mountain_car", windy_mountain_car::run},
  };
  return table;
}

}  // namespace

const AppRun& find_app_run(const std::string& name) {
  const auto& table = runs();
  const auto found = table.find(name);
  if (found == table.end()) {
    throw std::invalid_argument(fmt::format("no app run named '{}' (there are: {})", name,
                                            fmt::join(app_run_names(), ", ")));
  }
  return found->second;
}

nlohmann::json run_or_resume(const std::string& name, RunRequest request) {
  const std::filesystem::path dir = request.options.out;
  if (std::filesystem::exists(dir / "summary.json")) {
    return nlohmann::json::parse(read_text_file(dir / "summary.json"));
  }
  if (resumable_run(dir)) {
    request.resume_dir = dir.string();
    request.options = CommonOptions{};  // the run's own config.yaml holds them
    request.algo.clear();
  }
  return find_app_run(name)(request);
}

std::vector<std::string> app_run_names() {
  std::vector<std::string> names;
  for (const auto& [name, run] : runs()) names.push_back(name);
  return names;
}

}  // namespace rl::app
