#pragma once
// Tabular agents by name, for apps and configs.

#include <memory>
#include <string>
#include <vector>

#include "agents/tabular/tabular_agent.hpp"

namespace rl {

/// q_learning, sarsa, expected_sarsa, double_q_learning.
const std::vector<std::string>& tabular_algorithms();

/// Throws std::invalid_argument listing the valid names if `algorithm` is unknown.
std::unique_ptr<TabularAgent> make_tabular_agent(const std::string& algorithm, int num_states,
                                                 int num_actions, const TabularConfig& config,
                                                 std::uint64_t seed);

}  // namespace rl
