#include "apps/frozen_lake/run_config.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "agents/tabular/tabular_factory.hpp"

namespace rl::app {

void FrozenLakeRunConfig::bind(Config& binder) {
  binder.bind("env", &env, "environment ID");
  binder.bind("env_kwargs", &env_kwargs, "environment keywords");
  binder.bind_choice("algorithm", &algorithm, tabular_algorithms(), "tabular learning algorithm");
  binder.bind("episodes", &episodes, "training episodes");
  agent.bind(binder);
  run.bind(binder);
}

void FrozenLakeRunConfig::validate() const {
  auto positive = [](const char* key, int value) {
    if (value <= 0)
      throw std::invalid_argument(fmt::format("{} must be positive, got {}", key, value));
  };
  positive("episodes", episodes);
  agent.validate();
  run.validate();
  if (run.checkpoint_every > 0) {
    throw std::invalid_argument(
        "checkpoint_every: frozen_lake trains in well under a second and keeps no checkpoints");
  }
}

std::string default_config_name(const std::string& env, const Kwargs& kwargs) {
  const auto slippery = kwargs.find("is_slippery");
  const bool is_slippery = slippery == kwargs.end() || parse_bool(slippery->second).value_or(true);
  if (!is_slippery) return "deterministic";
  const auto map = kwargs.find("map_name");
  const bool big = env == "FrozenLake8x8-v1" ? map == kwargs.end() || map->second != "4x4"
                                             : map != kwargs.end() && map->second != "4x4";
  return big ? "slippery_8x8" : "slippery_4x4";
}

}  // namespace rl::app
