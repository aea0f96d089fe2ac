// Env step throughput, typed interface, random actions. Run pinned:
//   taskset -c 0 build/tests/bench/rl_bench --benchmark_filter=Env
#include <benchmark/benchmark.h>

#include "envs/registry.hpp"

namespace {

void BM_EnvStep(benchmark::State& state, const char* id, rl::Kwargs kwargs) {
  auto env = rl::make_env<int, int>(id, kwargs);
  rl::Rng rng(0);
  const auto& actions = std::get<rl::Discrete>(env->action_space());
  env->reset(0);
  for (auto _ : state) {
    auto step = env->step(actions.sample(rng));
    benchmark::DoNotOptimize(step);
    if (step.done()) env->reset();
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(BM_EnvStep, FrozenLake4x4Slippery, "FrozenLake-v1", rl::Kwargs{});
BENCHMARK_CAPTURE(BM_EnvStep, FrozenLake8x8Slippery, "FrozenLake8x8-v1", rl::Kwargs{});
BENCHMARK_CAPTURE(BM_EnvStep, FrozenLake4x4Deterministic, "FrozenLake-v1",
                  rl::Kwargs{{"is_slippery", "false"}});

}  // namespace
