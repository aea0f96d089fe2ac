#pragma once
// Greedy checks during training: early stopping and keeping the best policy.
//
// Value-based and policy-gradient agents alike can learn a solving policy and
// then lose it to later updates. A greedy check plays a few episodes with the
// current greedy policy (side by side, one batched forward pass per step, see
// evaluate_batched) whenever a training episode suggests the policy may be good.
// The caller keeps a snapshot of the parameters whenever record() says a check is
// the best so far, and stops training once one passes.

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "rl/evaluation.hpp"

namespace rl {

class Config;

struct GreedyCheckConfig {
  int episodes = 0;             ///< greedy episodes per check; 0 = no checks
  double solved_return = 475;   ///< the return a check's episodes must reach
  std::int64_t min_gap = 1000;  ///< env steps from one check to the next, at least
  /// Training episodes whose mean return must reach solved_return -
  /// trigger_margin to trigger a check (1: any single episode).
  int trigger_window = 1;
  /// How far below solved_return training returns may be and still trigger a
  /// check: exploration can keep them below what the greedy policy reaches.
  double trigger_margin = 0.0;
  /// "every": a check passes when every episode reaches solved_return (for envs
  /// with a ceiling, like CartPole); "mean": when their mean does (LunarLander).
  std::string criterion = "every";
  /// A check every this many units of the run's budget (episodes or env steps),
  /// whatever the training returns, in place of the trigger above; 0 = off.
  std::int64_t every = 0;
  /// Which check is best: "return" (the highest mean return) or "goal" (the
  /// largest share of episodes that terminated, that is reached the goal, then
  /// the highest mean return: for envs whose only termination is success).
  std::string rank = "return";
  /// Whether a check that passes ends training; if not, checks go on and the
  /// best one is kept.
  bool stop_when_solved = true;

  void bind(Config& config, const std::string& prefix = "check.");
  void validate() const;
};

class GreedyChecks {
 public:
  explicit GreedyChecks(GreedyCheckConfig config) : config_(config) {}

  bool enabled() const { return config_.episodes > 0; }
  const GreedyCheckConfig& config() const { return config_; }
  /// Whether to check now, given the mean return of the last trigger_window
  /// training episodes (exploration included) at `env_steps`: it reached
  /// solved_return and the last check is at least min_gap steps ago.
  bool due(double training_return, std::int64_t env_steps) const;
  /// The seed of the next check's first episode: each check plays fresh episodes.
  std::uint64_t next_seed(std::uint64_t run_seed) const;
  /// Records a check made at `env_steps`, after `train_seconds` of training;
  /// returns whether it is the best so far (by `rank`; ties go to the later
  /// one), whose parameters the caller should keep.
  bool record(const Evaluation& check, std::int64_t env_steps, double train_seconds = 0);

  bool solved() const { return solved_; }
  /// Whether a check passed and training should stop there.
  bool stops_training() const { return solved_ && config_.stop_when_solved; }
  int count() const { return count_; }
  double best_mean() const { return best_mean_; }
  std::int64_t best_step() const { return best_step_; }
  /// Env steps at the first check that passed; -1 if none has.
  std::int64_t solved_step() const { return solved_step_; }
  /// Training seconds at the first check that passed; -1 if none has.
  double solved_seconds() const { return solved_seconds_; }

  nlohmann::json to_json() const;
  void load_json(const nlohmann::json& state);

 private:
  GreedyCheckConfig config_;
  int count_ = 0;
  std::int64_t last_step_ = -1;
  double best_mean_ = 0.0;
  double best_goal_share_ = 0.0;
  std::int64_t best_step_ = -1;
  bool solved_ = false;
  std::int64_t solved_step_ = -1;
  double solved_seconds_ = -1;
};

}  // namespace rl
