// Training throughput of the tabular agents: one benchmark iteration is one
// training episode on slippery FrozenLake 4x4; items are env steps.
#include <benchmark/benchmark.h>

#include "agents/tabular/tabular_factory.hpp"
#include "envs/registry.hpp"

namespace {

void BM_TabularEpisode(benchmark::State& state, const char* algorithm) {
  auto env = rl::make_env<int, int>("FrozenLake-v1");
  rl::TabularConfig config;
  config.epsilon = rl::Schedule::constant(0.1);
  auto agent = rl::make_tabular_agent(algorithm, 16, 4, config, 0);
  agent->train_episode(*env, 0);
  std::int64_t steps = 0;
  for (auto _ : state) steps += agent->train_episode(*env).length;
  state.SetItemsProcessed(steps);
}

BENCHMARK_CAPTURE(BM_TabularEpisode, QLearning, "q_learning");
BENCHMARK_CAPTURE(BM_TabularEpisode, Sarsa, "sarsa");
BENCHMARK_CAPTURE(BM_TabularEpisode, ExpectedSarsa, "expected_sarsa");
BENCHMARK_CAPTURE(BM_TabularEpisode, DoubleQLearning, "double_q_learning");

}  // namespace
