#include "agents/training/episodic_trainee.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace rl {

EpisodicTrainee::EpisodicTrainee(int episodes) : episodes_(episodes) {
  if (episodes_ < 1) throw std::invalid_argument("episodes must be at least 1");
}

void EpisodicTrainee::record(const EpisodeRecord& episode, bool reached_goal) {
  finished_.assign(1, episode);
  successes_.push_back(reached_goal ? 1.0 : 0.0);
  ++interval_episodes_;
  interval_length_ += episode.length;
}

std::vector<Metric> EpisodicTrainee::interval_metrics() const {
  const double n = std::max(interval_episodes_, 1);
  const double reached =
      std::accumulate(successes_.end() - interval_episodes_, successes_.end(), 0.0);
  return {{"success_rate", "", reached / n},
          {"mean_length", "charts/episodic_length", interval_length_ / n}};
}

void EpisodicTrainee::save_checkpoint(const std::filesystem::path&,
                                      const std::function<void(const std::filesystem::path&)>&) {
  throw std::invalid_argument(
      "this run trains in seconds and keeps no checkpoints: set checkpoint_every: 0");
}

void EpisodicTrainee::load_checkpoint(const std::filesystem::path&) {
  throw std::invalid_argument("this run keeps no checkpoints: it cannot be resumed");
}

}  // namespace rl
