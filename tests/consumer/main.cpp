// Subclasses the installed Q-learning agent (greedy-only exploration after a
// fixed number of episodes) and trains it on FrozenLake; exits non-zero unless it
// learns the deterministic map.
#include <agents/tabular/q_learning.hpp>
#include <agents/tabular/tabular_evaluation.hpp>
#include <cstdio>
#include <envs/registry.hpp>
#include <envs/toy_text/frozen_lake.hpp>

class CountingQLearning : public rl::QLearning {
 public:
  using QLearning::QLearning;
  int explore(int state) override {
    ++explored;
    return QLearning::explore(state);
  }
  long explored = 0;
};

int main() {
  auto env = rl::make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}});
  rl::TabularConfig config;
  config.epsilon = rl::Schedule::exponential(1.0, 0.01, 0.99, "episode");
  CountingQLearning agent(16, 4, config, /*seed=*/7);
  for (int episode = 0; episode < 1000; ++episode)
    agent.train_episode(*env, episode == 0 ? std::optional<std::uint64_t>(7) : std::nullopt);
  auto result = rl::evaluate_greedy(agent, *env, 100, 7, [](int s) { return s == 15; });
  std::printf("consumer: success %.2f after %ld explore() calls\n", result.success_rate(),
              agent.explored);
  return result.success_rate() == 1.0 && agent.explored == agent.steps_done() ? 0 : 1;
}
