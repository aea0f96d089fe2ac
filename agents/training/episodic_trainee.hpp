#pragma once
// What the trainees of agents that learn one whole episode at a time share
// (tabular agents, tile-coded Sarsa(lambda)): one advance() is one training
// episode, only the first reset is seeded, the budget counts episodes, each
// episode is recorded as a success or not, and there are no checkpoints (such
// runs take seconds).

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "rl/trainee.hpp"

namespace rl {

class EpisodicTrainee : public Trainee {
 public:
  void begin(std::uint64_t seed) override { first_reset_seed_ = seed; }
  const std::vector<EpisodeRecord>& finished_episodes() const override { return finished_; }
  std::int64_t budget() const override { return episodes_; }
  std::int64_t budget_used() const override { return static_cast<std::int64_t>(successes_.size()); }
  std::string budget_unit() const override { return "episodes"; }
  void start_interval() override { interval_episodes_ = 0, interval_length_ = 0; }

  /// Runs of seconds keep no checkpoints: both throw std::invalid_argument.
  bool keeps_checkpoints() const override { return false; }
  void save_checkpoint(const std::filesystem::path& dir,
                       const std::function<void(const std::filesystem::path&)>& extra) override;
  void load_checkpoint(const std::filesystem::path& dir) override;

  /// 1 for every training episode that reached its goal, 0 for the others.
  const std::vector<double>& successes() const { return successes_; }

 protected:
  /// Throws std::invalid_argument unless `episodes` >= 1.
  explicit EpisodicTrainee(int episodes);

  /// The reset seed of the next training episode: the run's for the first, then none.
  std::optional<std::uint64_t> next_reset_seed() { return std::exchange(first_reset_seed_, {}); }
  /// Records the episode just played.
  void record(const EpisodeRecord& episode, bool reached_goal);
  /// Over the episodes since the last progress row: the share that reached the
  /// goal and the mean length.
  std::vector<Metric> interval_metrics() const;

 private:
  int episodes_;
  std::optional<std::uint64_t> first_reset_seed_;
  std::vector<EpisodeRecord> finished_;
  std::vector<double> successes_;
  int interval_episodes_ = 0;
  double interval_length_ = 0;
};

}  // namespace rl
