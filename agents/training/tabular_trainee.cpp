#include "agents/training/tabular_trainee.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "agents/tabular/q_table_file.hpp"
#include "agents/tabular/tabular_evaluation.hpp"
#include "rl/stats.hpp"

namespace rl {

TabularTrainee::TabularTrainee(TabularAgent& agent, EnvMaker make_env, int episodes,
                               IsSuccess is_success)
    : EpisodicTrainee(episodes),
      agent_(agent),
      make_env_(std::move(make_env)),
      env_(make_env_()),
      is_success_(std::move(is_success)) {}

void TabularTrainee::advance() {
  const EpisodeRecord episode = agent_.train_episode(*env_, next_reset_seed());
  record(episode, episode.terminated && is_success_(agent_.last_state()));
  interval_td_error_ = max_keeping_nan(interval_td_error_, agent_.take_max_td_error());
}

std::vector<Metric> TabularTrainee::metrics() const {
  std::vector<Metric> metrics{
      {"epsilon", "charts/epsilon", agent_.epsilon()},
      {"alpha", "charts/learning_rate", agent_.alpha()},
      {"success_rate_100", "charts/success_rate", trailing_mean(successes(), 100)}};
  for (auto& metric : interval_metrics()) metrics.push_back(std::move(metric));
  metrics.push_back({"max_td_error", "losses/max_td_error", interval_td_error_});
  return metrics;
}

void TabularTrainee::start_interval() {
  EpisodicTrainee::start_interval();
  interval_td_errors_.push_back(interval_td_error_);
  interval_td_error_ = 0;
}

Evaluation TabularTrainee::play_greedy(DiscreteEnv& env, int episodes, std::uint64_t seed) {
  const TabularEvaluation played = evaluate_greedy(agent_, env, episodes, seed, is_success_);
  last_success_rate_ = played.success_rate();
  return played;
}

Evaluation TabularTrainee::greedy_check(int episodes, std::uint64_t seed) {
  if (!check_env_) check_env_ = make_env_();
  return play_greedy(*check_env_, episodes, seed);
}

void TabularTrainee::restore_best() {
  if (best_) agent_.set_q_table(*best_);
}

void TabularTrainee::save_best(const std::filesystem::path& dir) const {
  if (best_) save_q_table(dir / "best_q_table.csv", *best_);
}

void TabularTrainee::load_best(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "best_q_table.csv")) {
    best_ = load_q_table(dir / "best_q_table.csv");
  }
}

void TabularTrainee::export_policy(const std::filesystem::path& path) {
  save_q_table(path, agent_.q_table());
}

Evaluation TabularTrainee::evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                                std::uint64_t seed) {
  agent_.set_q_table(load_q_table(path));
  const auto env = filmed(make_env_());
  return play_greedy(*env, episodes, seed);
}

}  // namespace rl
