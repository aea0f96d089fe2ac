#include "agents/training/iql_trainee.hpp"

#include <fstream>
#include <sstream>

#include "rl/files.hpp"
#include "rl/stats.hpp"

namespace rl {

IqlTrainee::IqlTrainee(IndependentQLearning& agent, EnvMaker make_env)
    : EpisodicTrainee(agent.config().episodes),
      agent_(agent),
      make_env_(std::move(make_env)),
      env_(make_env_()) {}

void IqlTrainee::advance() {
  const EpisodeRecord episode = agent_.train_episode(*env_, next_reset_seed());
  record(episode, episode.terminated);
  interval_td_error_ = max_keeping_nan(interval_td_error_, agent_.take_max_td_error());
}

void IqlTrainee::start_interval() {
  EpisodicTrainee::start_interval();
  interval_td_error_ = 0.0;
}

std::vector<Metric> IqlTrainee::metrics() const {
  std::vector<Metric> metrics{
      {"epsilon", "charts/epsilon", agent_.epsilon()},
      {"success_rate_100", "charts/success_rate", trailing_mean(successes(), 100)},
      {"states_seen", "charts/states_seen", static_cast<double>(agent_.states_seen(0))}};
  for (auto& metric : interval_metrics()) metrics.push_back(std::move(metric));
  metrics.push_back({"max_td_error", "losses/max_td_error", interval_td_error_});
  return metrics;
}

Evaluation IqlTrainee::play_greedy(MultiAgentEnv& env, int episodes, std::uint64_t seed) {
  Rng ties(derive_seed(seed, "greedy ties"));
  Evaluation evaluation;
  for (int e = 0; e < episodes; ++e) {
    const EpisodeRecord episode =
        agent_.play_greedy(env, seed + static_cast<std::uint64_t>(e), ties);
    evaluation.returns.push_back(episode.episode_return);
    evaluation.lengths.push_back(episode.length);
    evaluation.terminated.push_back(episode.terminated);
  }
  return evaluation;
}

Evaluation IqlTrainee::greedy_check(int episodes, std::uint64_t seed) {
  if (!check_env_) check_env_ = make_env_();
  return play_greedy(*check_env_, episodes, seed);
}

void IqlTrainee::keep_best() {
  std::ostringstream tables;
  agent_.save_tables(tables);
  best_ = tables.str();
}

void IqlTrainee::restore_best() {
  if (!best_) return;
  std::istringstream tables(*best_);
  agent_.load_tables(tables, /*with_counters=*/false);
}

void IqlTrainee::save_best(const std::filesystem::path& dir) const {
  if (best_) write_file_atomically(dir / "best_q_tables.txt", *best_);
}

void IqlTrainee::load_best(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "best_q_tables.txt")) {
    best_ = read_text_file(dir / "best_q_tables.txt");
  }
}

void IqlTrainee::export_policy(const std::filesystem::path& path) {
  std::ostringstream tables;
  agent_.save_tables(tables);
  write_file_atomically(path, tables.str());
}

Evaluation IqlTrainee::evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                            std::uint64_t seed) {
  std::istringstream tables(read_text_file(path));
  try {
    agent_.load_tables(tables);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(path.string() + ": " + error.what());
  }
  const auto env = make_env_();
  return play_greedy(*env, episodes, seed);
}

}  // namespace rl
