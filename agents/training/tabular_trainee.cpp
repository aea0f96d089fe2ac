#include "agents/training/tabular_trainee.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "agents/tabular/q_table_file.hpp"
#include "agents/tabular/tabular_evaluation.hpp"
#include "rl/stats.hpp"

namespace rl {

TabularTrainee::TabularTrainee(TabularAgent& agent, EnvMaker make_env, int episodes,
                               IsSuccess is_success)
    : agent_(agent),
      make_env_(std::move(make_env)),
      env_(make_env_()),
      episodes_(episodes),
      is_success_(std::move(is_success)) {
  if (episodes_ < 1) throw std::invalid_argument("episodes must be at least 1");
}

void TabularTrainee::advance() {
  // Only the first episode's reset is seeded; the env's own generator goes on from there.
  const EpisodeRecord record = agent_.train_episode(*env_, first_reset_seed_);
  first_reset_seed_.reset();
  finished_.assign(1, record);
  ++interval_episodes_;
  successes_.push_back(record.terminated && is_success_(agent_.last_state()) ? 1.0 : 0.0);
  interval_length_ += record.length;
  interval_td_error_ = std::max(interval_td_error_, agent_.take_max_td_error());
}

std::vector<Metric> TabularTrainee::metrics() const {
  const double n = std::max(interval_episodes_, 1);
  const double interval_successes =
      std::accumulate(successes_.end() - interval_episodes_, successes_.end(), 0.0);
  return {{"epsilon", "charts/epsilon", agent_.epsilon()},
          {"alpha", "charts/learning_rate", agent_.alpha()},
          {"success_rate", "", interval_successes / n},
          {"success_rate_100", "charts/success_rate", trailing_mean(successes_, 100)},
          {"mean_length", "charts/episodic_length", interval_length_ / n},
          {"max_td_error", "losses/max_td_error", interval_td_error_}};
}

void TabularTrainee::start_interval() {
  interval_td_errors_.push_back(interval_td_error_);
  interval_episodes_ = 0;
  interval_length_ = interval_td_error_ = 0;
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
  const auto env = make_env_();
  return play_greedy(*env, episodes, seed);
}

void TabularTrainee::save_checkpoint(const std::filesystem::path&,
                                     const std::function<void(const std::filesystem::path&)>&) {
  throw std::invalid_argument(
      "a tabular run trains in well under a second and keeps no checkpoints: set "
      "checkpoint_every: 0");
}

void TabularTrainee::load_checkpoint(const std::filesystem::path&) {
  throw std::invalid_argument("a tabular run keeps no checkpoints: it cannot be resumed");
}

}  // namespace rl
