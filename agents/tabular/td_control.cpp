// The TD targets of SARSA and Expected SARSA, and Double Q-learning's update
// (Q-learning's rule is the base class's).

#include "agents/tabular/double_q_learning.hpp"
#include "agents/tabular/expected_sarsa.hpp"
#include "agents/tabular/sarsa.hpp"

namespace rl {

double Sarsa::next_value(int next_state, int next_action) const {
  return q_(next_state, next_action);
}

double ExpectedSarsa::next_value(int next_state, int /*next_action*/) const {
  return expected_q(next_state);
}

DoubleQLearning::DoubleQLearning(int num_states, int num_actions, TabularConfig config,
                                 std::uint64_t seed)
    : TabularAgent(num_states, num_actions, std::move(config), seed), q_a_(q_), q_b_(q_) {}

double DoubleQLearning::learn(const Transition& t, int /*next_action*/) {
  const bool update_a = uniform01(rng_) < 0.5;
  Eigen::MatrixXd& chosen = update_a ? q_a_ : q_b_;
  const Eigen::MatrixXd& other = update_a ? q_b_ : q_a_;
  double bootstrap = 0.0;
  if (!t.terminated) {
    bootstrap = config_.gamma * other(t.next_state, argmax_row(chosen, t.next_state, rng_));
  }
  const double td_error = move_toward(chosen, t.state, t.action, t.reward + bootstrap);
  q_(t.state, t.action) = 0.5 * (q_a_(t.state, t.action) + q_b_(t.state, t.action));
  return td_error;
}

void DoubleQLearning::set_q_table(const Eigen::MatrixXd& q) {
  TabularAgent::set_q_table(q);
  q_a_ = q;
  q_b_ = q;
}

}  // namespace rl
