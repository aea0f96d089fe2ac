#pragma once
// Q-learning (Watkins & Dayan, "Q-learning", Machine Learning 8, 1992): off-policy
// TD control, target r + gamma * max_a Q(s', a). The workshop's agent; the base
// class's update is exactly this rule.

#include "agents/tabular/tabular_agent.hpp"

namespace rl {

class QLearning : public TabularAgent {
 public:
  using TabularAgent::TabularAgent;
  std::string name() const override { return "q_learning"; }
};

}  // namespace rl
