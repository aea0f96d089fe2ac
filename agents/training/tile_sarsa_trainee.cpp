#include "agents/training/tile_sarsa_trainee.hpp"

#include <filesystem>

#include "rl/evaluation.hpp"

namespace rl {

TileSarsaTrainee::TileSarsaTrainee(TileSarsa& agent, EnvMaker make_env, int episodes)
    : EpisodicTrainee(episodes), agent_(agent), make_env_(std::move(make_env)), env_(make_env_()) {}

void TileSarsaTrainee::advance() {
  const EpisodeRecord episode = agent_.train_episode(*env_, next_reset_seed());
  record(episode, episode.terminated);
}

std::vector<Metric> TileSarsaTrainee::metrics() const {
  std::vector<Metric> metrics{{"epsilon", "charts/epsilon", agent_.epsilon()}};
  for (auto& metric : interval_metrics()) metrics.push_back(std::move(metric));
  return metrics;
}

Evaluation TileSarsaTrainee::play_greedy(Env<Eigen::VectorXf, int>& env, int episodes,
                                         std::uint64_t seed) {
  return evaluate<Eigen::VectorXf, int>(
      env, episodes, seed, [&](const Eigen::VectorXf& obs) { return agent_.greedy(obs.data()); });
}

Evaluation TileSarsaTrainee::greedy_check(int episodes, std::uint64_t seed) {
  if (!check_env_) check_env_ = make_env_();
  return play_greedy(*check_env_, episodes, seed);
}

void TileSarsaTrainee::restore_best() {
  if (best_) agent_.set_weights(*best_);
}

void TileSarsaTrainee::save_best(const std::filesystem::path& dir) const {
  if (!best_) return;
  // The agent's own file format, written from a copy holding the best weights.
  TileSarsa copy = agent_;
  copy.set_weights(*best_);
  copy.save(dir / "best_policy.txt");
}

void TileSarsaTrainee::load_best(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir / "best_policy.txt")) return;
  TileSarsa copy = agent_;
  copy.load(dir / "best_policy.txt");
  best_ = copy.weights();
}

Evaluation TileSarsaTrainee::evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                                  std::uint64_t seed) {
  agent_.load(path);
  const auto env = filmed(make_env_());
  return play_greedy(*env, episodes, seed);
}

}  // namespace rl
