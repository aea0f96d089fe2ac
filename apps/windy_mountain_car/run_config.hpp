#pragma once
// Everything one windy_mountain_car run is configured by, with its YAML keys.

#include <string>
#include <vector>

#include "agents/linear/tile_sarsa.hpp"
#include "apps/windy_mountain_car/ppo_learner.hpp"
#include "rl/config.hpp"
#include "rl/parse.hpp"
#include "rl/training_run.hpp"

namespace rl::app::windy_mountain_car {

struct WindyRunConfig {
  std::string env = "WindyMountainCar-v0";
  Kwargs env_kwargs;
  std::string algo = "tile_sarsa";  ///< tile_sarsa | ppo
  TileSarsaConfig agent;
  PpoLearnerConfig ppo;
  int episodes = 1000;  ///< tile_sarsa: training episodes
  int threads = 1;      ///< LibTorch threads (PPO); results depend on the count
  std::vector<double> sweep_strengths = {0.0, 0.5, 1.0, 1.5, 2.0};
  bool sweep = false;  ///< train and score at every wind strength (--sweep)
  /// The training run's settings: eval_episodes (per policy, 1,000 here) and
  /// the greedy checks (check.*; off unless a config sets check.episodes).
  TrainingRunConfig run;

  WindyRunConfig() { run.eval_episodes = 1000; }
  void bind(Config& binder);
  /// Throws std::invalid_argument naming the bad key.
  void validate() const;
  /// The learner's name in plots and reports.
  std::string learner() const { return algo == "ppo" ? "PPO" : "tile-coded Sarsa(lambda)"; }
};

}  // namespace rl::app::windy_mountain_car
