#pragma once
// Expected SARSA (van Seijen et al., "A theoretical and empirical analysis of
// Expected Sarsa", ADPRL 2009): target r + gamma * E_{a ~ pi}[Q(s', a)] under the
// epsilon-greedy policy, which removes SARSA's variance from sampling a'.

#include "agents/tabular/tabular_agent.hpp"

namespace rl {

class ExpectedSarsa : public TabularAgent {
 public:
  using TabularAgent::TabularAgent;
  std::string name() const override { return "expected_sarsa"; }
  double next_value(int next_state, int next_action) const override;
};

}  // namespace rl
