#pragma once
// SARSA (Rummery & Niranjan, "On-line Q-learning using connectionist systems",
// 1994): on-policy TD control, target r + gamma * Q(s', a') with a' the action the
// behaviour policy takes next.

#include "agents/tabular/tabular_agent.hpp"

namespace rl {

class Sarsa : public TabularAgent {
 public:
  using TabularAgent::TabularAgent;
  std::string name() const override { return "sarsa"; }
  double next_value(int next_state, int next_action) const override;
};

}  // namespace rl
