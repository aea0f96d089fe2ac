#pragma once
// The base of the tabular agents: a Q-table Q[state][action] (Eigen), an
// epsilon-greedy behaviour policy, and one training episode as a loop that
// subclasses change through three hooks:
//   explore(state)          the behaviour policy (epsilon-greedy here)
//   next_value(s', a')      the value of the next state in the TD target
//                           r + gamma * next_value: what tells Q-learning, SARSA
//                           and Expected SARSA apart
//   learn(transition, a')   the whole update (Double Q-learning replaces it); a'
//                           is the action the behaviour policy takes next
// Bootstrapping uses `terminated` only: a time limit (`truncated`) is not a
// terminal state, so the value of the last state still counts.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "rl/env.hpp"
#include "rl/random.hpp"
#include "rl/schedule.hpp"
#include "rl/wrappers.hpp"

namespace rl {

class Config;

/// Settings shared by every tabular agent.
struct TabularConfig {
  /// Step size of the update; constant 0.1 in the workshop.
  Schedule alpha = Schedule::constant(0.1);
  /// Discount factor, in [0, 1]; 0.99 in the workshop.
  double gamma = 0.99;
  /// Exploration rate of the epsilon-greedy behaviour policy; the workshop's
  /// 1.0 decaying by 0.995 per step to 0.01.
  Schedule epsilon = Schedule::exponential(1.0, 0.01, 0.995, "step");
  /// How the greedy action is chosen among equal Q-values: "random" (uniform over
  /// the tied actions) or "first" (the lowest index, as numpy's argmax). With
  /// "first" and an all-zero row, FrozenLake's agent always walks Left.
  std::string tie_break = "random";
  /// Initial value of every Q-table entry.
  double initial_q = 0.0;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// Binds every field to `config` under `prefix` ("" for top-level keys).
  void bind(Config& config, const std::string& prefix = "");
};

/// The index a of the largest of values[a * stride], a in [0, n): with
/// tie_break "random" uniform among the tied maxima (drawn from `rng`), with
/// "first" the lowest.
int argmax(const double* values, int n, int stride, const std::string& tie_break, Rng& rng);

/// One transition, as the agent learns from it.
struct Transition {
  int state;
  int action;
  double reward;
  int next_state;
  bool terminated;
};

/// The larger of `a` and `b`, or NaN if either is: a running maximum that
/// keeps a NaN instead of skipping it, as std::max does.
inline double max_keeping_nan(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::quiet_NaN() : std::max(a, b);
}

class TabularAgent {
 public:
  TabularAgent(int num_states, int num_actions, TabularConfig config, std::uint64_t seed);
  virtual ~TabularAgent() = default;
  TabularAgent(const TabularAgent&) = delete;
  TabularAgent& operator=(const TabularAgent&) = delete;

  /// Short name for reports ("q_learning").
  virtual std::string name() const = 0;

  /// Runs one episode with the behaviour policy, learning from every transition.
  /// `reset_seed` seeds the env's reset (see Env::reset).
  virtual EpisodeRecord train_episode(DiscreteEnv& env,
                                      std::optional<std::uint64_t> reset_seed = std::nullopt);

  /// The behaviour policy: epsilon-greedy on the Q-table.
  virtual int explore(int state);
  /// The greedy action for `state`, breaking ties as the config says.
  int greedy(int state, Rng& rng) const;

  /// The update from one transition: moves Q(s, a) toward r + gamma * next_value
  /// (r alone when terminated) by the step size; returns the TD error.
  virtual double learn(const Transition& transition, int next_action);
  /// The value of the next state in the TD target; max_a Q(s', a) here (Q-learning).
  virtual double next_value(int next_state, int next_action) const;

  const Eigen::MatrixXd& q_table() const { return q_; }
  /// Replaces the Q-table (loading a saved one); throws if the shape differs.
  virtual void set_q_table(const Eigen::MatrixXd& q);

  const TabularConfig& config() const { return config_; }
  double epsilon() const { return config_.epsilon.value(steps_, episodes_); }
  double alpha() const { return config_.alpha.value(steps_, episodes_); }
  std::int64_t steps_done() const { return steps_; }
  std::int64_t episodes_done() const { return episodes_; }
  /// The state the last training episode ended in (-1 before any).
  int last_state() const { return last_state_; }
  /// The largest |TD error| seen since the last call: shows when learning has
  /// stalled. NaN if any of them was (a NaN reward), so that the training run's
  /// check of the numbers sees it.
  double take_max_td_error();

  int num_states() const { return static_cast<int>(q_.rows()); }
  int num_actions() const { return static_cast<int>(q_.cols()); }

 protected:
  double max_q(int state) const { return q_.row(state).maxCoeff(); }
  /// Sum over actions of pi(a|state) Q(state, a) for the epsilon-greedy policy.
  double expected_q(int state) const;
  /// Greedy action of an arbitrary table row (Double Q-learning needs it).
  int argmax_row(const Eigen::MatrixXd& table, int state, Rng& rng) const;
  /// Moves table(s, a) toward `target` by the step size; returns and records the TD error.
  double move_toward(Eigen::MatrixXd& table, int state, int action, double target);

  TabularConfig config_;
  Eigen::MatrixXd q_;
  Rng rng_;

 private:
  std::int64_t steps_ = 0;
  std::int64_t episodes_ = 0;
  int last_state_ = -1;
  double max_td_error_ = 0.0;
};

}  // namespace rl
