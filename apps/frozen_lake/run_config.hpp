#pragma once
// Everything one frozen_lake run is configured by, with its YAML keys.

#include <string>

#include "agents/tabular/tabular_agent.hpp"
#include "rl/config.hpp"
#include "rl/parse.hpp"
#include "rl/training_run.hpp"

namespace rl::app {

struct FrozenLakeRunConfig {
  std::string env = "FrozenLake-v1";  ///< registered ID
  Kwargs env_kwargs;                  ///< env keywords, as rl_env --kw takes them
  std::string algorithm =
      "q_learning";     ///< q_learning | sarsa | expected_sarsa | double_q_learning
  int episodes = 2000;  ///< training episodes
  TabularConfig agent;  ///< alpha, gamma, epsilon, tie_break, initial_q
  /// The training run's settings: eval_episodes (greedy evaluation episodes,
  /// 10,000 here), log_every (episodes per progress row, 100 here), check.*.
  TrainingRunConfig run;

  FrozenLakeRunConfig() {
    run.eval_episodes = 10000;
    run.log_every = 100;
  }

  void bind(Config& binder);
  /// Throws std::invalid_argument naming the bad key.
  void validate() const;
};

/// The shipped config that suits `env` with `kwargs`: deterministic_4x4,
/// slippery_4x4 or slippery_8x8 (by map size and slipperiness).
std::string default_config_name(const std::string& env, const Kwargs& kwargs);

}  // namespace rl::app
