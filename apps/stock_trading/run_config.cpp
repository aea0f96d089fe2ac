#include "apps/stock_trading/run_config.hpp"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

namespace rl::app::stock_trading {

RunConfig::RunConfig() {
  // Trading rewards are log returns of about 0.01 a month: a short horizon,
  // small networks, and a budget a laptop trains 80 runs of in minutes.
  dqn.total_steps = 30000;
  dqn.gamma = 0.9;
  dqn.buffer_size = 30000;
  dqn.learning_starts = 1000;
  dqn.train_freq = 4;
  dqn.target_update_interval = 1000;
  dqn.epsilon = Schedule::linear(1.0, 0.05, 15000, "step");
  ppo.total_steps = 60000;
  ppo.n_steps = 120;
  ppo.gamma = 0.9;
  ppo.ent_coef = 0.01;
  ppo.normalize_reward = true;
  run.eval_episodes = 1;  // a validation period plays one deterministic episode
  run.check.episodes = 1;
  run.check.every = 2000;
  run.check.solved_return = 1e9;  // never "solved": every check runs, the best is kept
  run.check.stop_when_solved = false;
}

void RunConfig::bind(Config& binder) {
  binder.bind("env", &env, "StockTrading-v0 (walk-forward) or WorkshopStockTrading-v0");
  binder.bind("env_kwargs", &env_kwargs, "environment keywords");
  binder.bind("algos", &algos, "agents to train, comma-separated: dqn, ppo");
  binder.bind("seeds", &seeds, "training seeds per agent and fold");
  binder.bind("test_years", &test_years, "first year of each test period");
  binder.bind("fold_years", &fold_years, "years in a test period");
  binder.bind("validation_years", &validation_years,
              "years before a test period on which policies are selected");
  binder.bind("window", &window, "periods per training episode (random starts)");
  binder.bind_choice("ppo_positions", &ppo_positions, {"discrete", "box"},
                     "PPO's positions: discrete {0, 0.5, 1} or box [0, 1]");
  binder.bind("dqn_envs", &dqn_envs, "DQN's training envs");
  binder.bind("ppo_envs", &ppo_envs, "PPO's training envs");
  dqn.bind(binder, "dqn.");
  ppo.bind(binder, "ppo.");
  binder.bind("bootstrap_block", &bootstrap_block, "periods per bootstrap block");
  binder.bind("bootstrap_resamples", &bootstrap_resamples, "bootstrap resamples");
  binder.bind("threads", &threads, "LibTorch threads");
  binder.bind("fresh_paths", &fresh_paths, "workshop env: fresh synthetic paths evaluated");
  run.bind(binder);
}

std::vector<std::string> RunConfig::algo_list() const {
  std::vector<std::string> list;
  std::stringstream stream(algos);
  for (std::string item; std::getline(stream, item, ',');) {
    if (!item.empty()) list.push_back(item);
  }
  return list;
}

void RunConfig::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(env == "StockTrading-v0" || workshop_env(),
          fmt::format("env: stock_trading runs StockTrading-v0 or WorkshopStockTrading-v0, not {}",
                      env));
  const auto list = algo_list();
  require(!list.empty(), "algos: name at least one of dqn, ppo");
  for (const auto& algo : list) {
    require(algo == "dqn" || algo == "ppo",
            fmt::format("algos: '{}' is not one of dqn, ppo", algo));
  }
  require(seeds >= 1, fmt::format("seeds must be at least 1, got {}", seeds));
  require(!test_years.empty(), "test_years: name at least one year");
  for (std::size_t i = 1; i < test_years.size(); ++i) {
    require(test_years[i] >= test_years[i - 1] + fold_years,
            fmt::format("test_years: {} starts before the test period of {} ends (fold_years {})",
                        test_years[i], test_years[i - 1], fold_years));
  }
  require(fold_years >= 1, "fold_years must be at least 1");
  require(validation_years >= 1, "validation_years must be at least 1");
  require(window >= 2, fmt::format("window must be at least 2, got {}", window));
  require(dqn_envs >= 1 && ppo_envs >= 1, "dqn_envs and ppo_envs must be at least 1");
  require(bootstrap_block >= 1, "bootstrap_block must be at least 1");
  require(bootstrap_resamples >= 100, "bootstrap_resamples must be at least 100");
  require(fresh_paths >= 1, "fresh_paths must be at least 1");
  dqn.validate();
  ppo.validate();
  run.validate();
}

void RunConfig::validate_walk_forward() const {
  for (const char* owned : {"start", "end", "window", "positions"}) {
    if (env_kwargs.count(owned)) {
      throw std::invalid_argument(
          fmt::format("env_kwargs.{}: the walk-forward's folds set it (test_years, fold_years, "
                      "validation_years, window, ppo_positions)",
                      owned));
    }
  }
}

}  // namespace rl::app::stock_trading
