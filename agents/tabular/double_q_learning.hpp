#pragma once
// Double Q-learning (van Hasselt, "Double Q-learning", NeurIPS 2010): two tables;
// each update picks one at random, selects the best next action with it and
// evaluates that action with the other, removing Q-learning's maximisation bias.
// The behaviour and greedy policies use the mean of the two tables.

#include "agents/tabular/tabular_agent.hpp"

namespace rl {

class DoubleQLearning : public TabularAgent {
 public:
  DoubleQLearning(int num_states, int num_actions, TabularConfig config, std::uint64_t seed);
  std::string name() const override { return "double_q_learning"; }
  double learn(const Transition& t, int next_action) override;
  /// Sets both tables to `q`.
  void set_q_table(const Eigen::MatrixXd& q) override;

 private:
  Eigen::MatrixXd q_a_;
  Eigen::MatrixXd q_b_;
};

}  // namespace rl
