#pragma once
// Watches a tabular training run and says in plain words what looks wrong:
// exploration that reached its floor before any reward was seen, Q-values that
// stopped changing, and a greedy policy far below training or below the optimum.

#include <cstdint>
#include <optional>
#include <vector>

#include "agents/tabular/tabular_agent.hpp"
#include "rl/diagnostics.hpp"

namespace rl::app {

class TrainingWatch {
 public:
  explicit TrainingWatch(TabularConfig config) : config_(std::move(config)) {}

  /// After every training episode.
  void after_episode(int episode, const TabularAgent& agent, const EpisodeRecord& record);

  /// Adds the warnings for the finished run (or the evaluated Q-table) to
  /// `diagnostics`; `interval_td_errors` is the largest |TD error| of every
  /// progress interval, in order.
  void diagnose(Diagnostics& diagnostics, bool eval_only, double eval_success,
                double train_success_100, double optimal_success,
                const std::vector<double>& interval_td_errors, const TabularAgent& agent) const;
  /// The first training episode with a non-zero return (0-based), if any.
  std::optional<int> first_reward_episode() const { return first_reward_episode_; }

 private:
  TabularConfig config_;
  std::optional<int> first_reward_episode_;
  std::optional<int> floor_episode_;
  std::int64_t floor_steps_ = 0;
};

}  // namespace rl::app
