#pragma once
// Tabular independent Q-learning (agents/multi_agent/independent_q_learning.hpp)
// as a Trainee: one advance() is one training episode; an episode succeeds
// when the task terminates (CoopGoal-v0: all agents on the goal together);
// the policy file is the agents' Q-tables as text (q_tables.txt).

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "agents/multi_agent/independent_q_learning.hpp"
#include "agents/training/episodic_trainee.hpp"

namespace rl {

class IqlTrainee : public EpisodicTrainee {
 public:
  using EnvMaker = std::function<std::unique_ptr<MultiAgentEnv>()>;

  IqlTrainee(IndependentQLearning& agent, EnvMaker make_env);

  void advance() override;
  std::int64_t env_steps() const override { return agent_.env_steps(); }
  std::int64_t updates() const override { return agent_.env_steps(); }
  /// epsilon, the share of the last 100 episodes that reached the goal, the
  /// states seen, and over the episodes since the last progress row: the share
  /// that reached it, the mean length, the largest |TD error|.
  std::vector<Metric> metrics() const override;
  /// Whether every TD error since the last row was finite: a NaN or infinite
  /// reward stops the run at the episode that met it.
  bool updates_finite() const override { return std::isfinite(interval_td_error_); }
  void start_interval() override;

  /// Greedy episodes; each one's return is the team's (the agents' sum).
  Evaluation greedy_check(int episodes, std::uint64_t seed) override;
  void keep_best() override;
  void restore_best() override;
  void save_best(const std::filesystem::path& dir) const override;
  void load_best(const std::filesystem::path& dir) override;

  std::string policy_file_name() const override { return "q_tables.txt"; }
  void export_policy(const std::filesystem::path& path) override;
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override;

 private:
  Evaluation play_greedy(MultiAgentEnv& env, int episodes, std::uint64_t seed);

  IndependentQLearning& agent_;
  EnvMaker make_env_;
  std::unique_ptr<MultiAgentEnv> env_, check_env_;
  std::optional<std::string> best_;  ///< the tables as text
  double interval_td_error_ = 0.0;   ///< the largest |TD error| since the last row
};

}  // namespace rl
