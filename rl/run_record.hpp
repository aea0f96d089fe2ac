#pragma once
// What a training run keeps beside the agent's own checkpoint: the
// seed, every episode's return and end step, the greedy checks, the progress
// rows and the training time so far, and whatever else the app needs
// (`extra`). Written into the checkpoint folder as run.json, so that --resume
// continues the logs and plots where the killed run left them.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

namespace rl {

struct RunRecord {
  std::uint64_t seed = 0;
  std::vector<double> episode_returns;
  std::vector<double> episode_end_steps;
  nlohmann::json checks;                      ///< GreedyChecks::to_json()
  std::vector<std::vector<double>> progress;  ///< CsvLog::rows()
  double train_seconds = 0;
  nlohmann::json extra = nlohmann::json::object();

  void save(const std::filesystem::path& dir) const;
  /// Throws naming the file if it is missing or malformed.
  static RunRecord load(const std::filesystem::path& dir);
};

}  // namespace rl
