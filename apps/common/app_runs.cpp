#include "apps/common/app_runs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <stdexcept>

#include "apps/cartpole_dqn/run.hpp"
#include "apps/continuous_control/run.hpp"
#include "apps/frozen_lake/run.hpp"
#include "apps/lunar_lander/run.hpp"
#include "apps/multi_agent/run.hpp"
#include "apps/stock_trading/run.hpp"
#include "apps/windy_mountain_car/run.hpp"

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

std::vector<std::string> app_run_names() {
  std::vector<std::string> names;
  for (const auto& [name, run] : runs()) names.push_back(name);
  return names;
}

}  // namespace rl::app
