#pragma once
// A tabular agent (agents/tabular/tabular_agent.hpp) as an rl::Trainee, so that
// rl::TrainingRun trains it like any deep agent: one advance() is one training
// episode, the budget is counted in episodes, the saved policy is the Q-table
// file (agents/tabular/q_table_file.hpp), and greedy checks and the final
// evaluation play the greedy policy on envs of their own.

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "agents/tabular/tabular_agent.hpp"
#include "agents/training/episodic_trainee.hpp"

namespace rl {

class TabularTrainee : public EpisodicTrainee {
 public:
  /// Makes one fresh env of the run's kind.
  using EnvMaker = std::function<std::unique_ptr<DiscreteEnv>()>;
  /// Whether an episode that ended in `final_state` reached its goal.
  using IsSuccess = std::function<bool(int final_state)>;

  TabularTrainee(TabularAgent& agent, EnvMaker make_env, int episodes, IsSuccess is_success);

  void advance() override;
  std::int64_t env_steps() const override { return agent_.steps_done(); }
  /// One TD update per env step.
  std::int64_t updates() const override { return agent_.steps_done(); }
  /// epsilon, alpha, the share of the last 100 episodes that reached the goal,
  /// and over the episodes since the last progress row: the share that reached
  /// it, the mean length, the largest |TD error|.
  std::vector<Metric> metrics() const override;
  /// Whether every TD error since the last row was finite: a NaN or infinite
  /// reward stops the run at the episode that met it.
  bool updates_finite() const override { return std::isfinite(interval_td_error_); }
  void start_interval() override;

  Evaluation greedy_check(int episodes, std::uint64_t seed) override;
  void keep_best() override { best_ = agent_.q_table(); }
  void restore_best() override;
  void save_best(const std::filesystem::path& dir) const override;
  void load_best(const std::filesystem::path& dir) override;

  std::string policy_file_name() const override { return "q_table.csv"; }
  void export_policy(const std::filesystem::path& path) override;
  /// Loads the Q-table file into the agent and plays it greedily.
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override;

  /// The largest |TD error| of every closed progress interval, in order.
  const std::vector<double>& interval_td_errors() const { return interval_td_errors_; }
  /// The success rate of the last greedy evaluation (a check or the final one).
  double last_success_rate() const { return last_success_rate_; }

 protected:
  TabularAgent& agent_;

 private:
  Evaluation play_greedy(DiscreteEnv& env, int episodes, std::uint64_t seed);

  EnvMaker make_env_;
  std::unique_ptr<DiscreteEnv> env_, check_env_;
  IsSuccess is_success_;
  std::optional<Eigen::MatrixXd> best_;
  double interval_td_error_ = 0;  ///< since the last progress row
  std::vector<double> interval_td_errors_;
  double last_success_rate_ = 0;
};

}  // namespace rl
