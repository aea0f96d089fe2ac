#pragma once
// Tile-coded Sarsa(lambda) (agents/linear/tile_sarsa.hpp) as an rl::Trainee:
// one advance() is one training episode, the budget counts episodes, an
// episode that terminates reached the goal (Mountain Car's only termination),
// and the saved policy is the agent's text file of tiling and weights.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>

#include "agents/linear/tile_sarsa.hpp"
#include "agents/training/episodic_trainee.hpp"

namespace rl {

class TileSarsaTrainee : public EpisodicTrainee {
 public:
  using EnvMaker = std::function<std::unique_ptr<Env<Eigen::VectorXf, int>>()>;

  TileSarsaTrainee(TileSarsa& agent, EnvMaker make_env, int episodes);

  void advance() override;
  std::int64_t env_steps() const override { return agent_.steps(); }
  /// One update per env step.
  std::int64_t updates() const override { return agent_.steps(); }
  /// epsilon, and over the episodes since the last progress row: the share
  /// that reached the goal and the mean length.
  std::vector<Metric> metrics() const override;

  Evaluation greedy_check(int episodes, std::uint64_t seed) override;
  void keep_best() override { best_ = agent_.weights(); }
  void restore_best() override;
  void save_best(const std::filesystem::path& dir) const override;
  void load_best(const std::filesystem::path& dir) override;

  std::string policy_file_name() const override { return "policy.txt"; }
  void export_policy(const std::filesystem::path& path) override { agent_.save(path); }
  /// Loads the policy file into the agent and plays it greedily.
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override;

 private:
  Evaluation play_greedy(Env<Eigen::VectorXf, int>& env, int episodes, std::uint64_t seed);

  TileSarsa& agent_;
  EnvMaker make_env_;
  std::unique_ptr<Env<Eigen::VectorXf, int>> env_, check_env_;
  std::optional<Eigen::VectorXd> best_;
};

}  // namespace rl
