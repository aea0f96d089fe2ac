#pragma once
// The workshop's exercise 5 (`hyperparameter_study --config workshop`): four
// DQN configurations on CartPole-v1, each the workshop's exercise-2 agent
// (cartpole_dqn's `workshop` config) with its own learning rate, gamma and
// per-step epsilon decay, trained for 200 episodes (stopping at a 50-episode
// mean of 195, looked at every 50 episodes) and evaluated over 5 episodes.
//
// First as the workshop does it, one seed: its plot and table. Then the same
// four over many seeds, judged as rliable does: the interquartile mean of the
// evaluation and of the final training mean, each with a 95 % stratified-
// bootstrap confidence interval, the probability of improvement of every pair,
// a plot with confidence bands, and a paragraph on whether the single-seed
// ranking survives.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rl::app::study {

/// One row of the workshop's table.
struct WorkshopConfig {
  std::string name;
  double learning_rate;
  double gamma;
  double epsilon_decay;  ///< epsilon is multiplied by this every env step
};

/// Conservative, Aggressive, Balanced, Slow Decay, as the workshop lists them.
const std::vector<WorkshopConfig>& workshop_configs();

struct WorkshopOptions {
  int seeds = 20;  ///< seeds first_seed .. first_seed + seeds - 1
  /// The first seed, whose run is the single-seed comparison.
  std::uint64_t first_seed = 0;
  int episodes = 200;     ///< training episodes per run
  int eval_episodes = 5;  ///< evaluation episodes of the saved policy
  int workers = 1;        ///< processes running trials side by side
  int resamples = 2000;   ///< bootstrap resamples per interval
  std::filesystem::path out;
  bool quiet = false;
};

/// Runs (or, for trials already in `out`, reads back) every trial, then writes
/// summary.json, REPORT.md, single_seed.png and seeds.png into `out`; returns
/// the summary.
nlohmann::json run_workshop_mode(const WorkshopOptions& options);

}  // namespace rl::app::study
