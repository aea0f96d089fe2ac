#include "agents/tabular/tabular_factory.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "agents/tabular/double_q_learning.hpp"
#include "agents/tabular/expected_sarsa.hpp"
#include "agents/tabular/q_learning.hpp"
#include "agents/tabular/sarsa.hpp"

namespace rl {

const std::vector<std::string>& tabular_algorithms() {
  static const std::vector<std::string> names{"q_learning", "sarsa", "expected_sarsa",
                                              "double_q_learning"};
  return names;
}

std::unique_ptr<TabularAgent> make_tabular_agent(const std::string& algorithm, int num_states,
                                                 int num_actions, const TabularConfig& config,
                                                 std::uint64_t seed) {
  if (algorithm == "q_learning")
    return std::make_unique<QLearning>(num_states, num_actions, config, seed);
  if (algorithm == "sarsa") return std::make_unique<Sarsa>(num_states, num_actions, config, seed);
  if (algorithm == "expected_sarsa") {
    return std::make_unique<ExpectedSarsa>(num_states, num_actions, config, seed);
  }
  if (algorithm == "double_q_learning") {
    return std::make_unique<DoubleQLearning>(num_states, num_actions, config, seed);
  }
  throw std::invalid_argument(fmt::format("unknown tabular algorithm '{}'; valid: {}", algorithm,
                                          fmt::join(tabular_algorithms(), ", ")));
}

}  // namespace rl
