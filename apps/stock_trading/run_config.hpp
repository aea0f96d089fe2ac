#pragma once
// stock_trading's configuration: the walk-forward folds, the agents and their
// training envs, the backtest statistics, and the workshop env's run.

#include <string>
#include <vector>

#include "agents/policy_gradient/ppo.hpp"
#include "agents/value_based/dqn.hpp"
#include "rl/config.hpp"
#include "rl/training_run.hpp"

namespace rl::app::stock_trading {

struct RunConfig {
  std::string env = "StockTrading-v0";
  /// StockTrading-v0's keywords (data, cost, fixed_fee, risk_penalty); the
  /// folds set start, end, window and positions themselves.
  Kwargs env_kwargs;
  std::string algos = "dqn,ppo";  ///< the agents trained, comma-separated
  int seeds = 5;                  ///< training seeds per agent and fold: seed, seed + 1, ...
  /// The first year of each test period (the 1950s to the 2020s, the last one
  /// running to the file's end).
  std::vector<int> test_years = {1950, 1960, 1970, 1980, 1990, 2000, 2010, 2020};
  int fold_years = 10;        ///< length of a test period
  int validation_years = 10;  ///< the years before a test period that select the policy
  int window = 120;           ///< periods per training episode, from random starts
  std::string ppo_positions = "discrete";  ///< discrete {0, 0.5, 1} or box [0, 1]
  int dqn_envs = 4, ppo_envs = 8;          ///< training envs stepped together
  DqnConfig dqn;
  PpoConfig ppo;
  int bootstrap_block = 12;  ///< periods per block of the Sharpe-difference bootstrap
  int bootstrap_resamples = 2000;
  int threads = 1;
  /// The workshop env: DQN's evaluation on this many fresh synthetic paths.
  int fresh_paths = 100;
  /// The training runs' own settings: checks on the validation period (one
  /// deterministic episode, every check.every env steps, the best kept).
  TrainingRunConfig run;

  RunConfig();
  void bind(Config& binder);
  /// Throws std::invalid_argument naming the bad key.
  void validate() const;
  /// What the walk-forward adds: the folds own start, end, window and positions.
  void validate_walk_forward() const;
  bool workshop_env() const { return env == "WorkshopStockTrading-v0"; }
  /// algos as a list.
  std::vector<std::string> algo_list() const;
};

}  // namespace rl::app::stock_trading
