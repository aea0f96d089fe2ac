// TD3's update, pinned to one core and one thread:
//   taskset -c 0 build/tests/bench/rl_bench --benchmark_filter=Td3
// BM_Td3Update/<closed form>/<width> is two updates, as TD3 takes them (each
// samples a batch of 256 and steps the twin critics; the second also steps
// the actor and moves the targets), of two width x width critics and a
// width x width actor on Pendulum-v1's sizes (3 observations, 1 action), the
// gradients through autograd (0) or in closed form (1,
// agents/actor_critic/td3_closed_form.hpp). Width 64 is the shipped Pendulum
// config; 256 is Stable-Baselines3's default.
#include <benchmark/benchmark.h>

#include "agents/actor_critic/td3.hpp"
#include "agents/torch_runtime.hpp"
#include "envs/registry.hpp"

namespace {

void BM_Td3Update(benchmark::State& state) {
  rl::set_torch_threads(1);
  rl::Td3Config config;
  config.closed_form_gradient = state.range(0) != 0;
  const int width = static_cast<int>(state.range(1));
  config.hidden = {width, width};
  config.batch_size = 256;
  config.learning_starts = 1000;
  rl::Td3 agent(3, rl::Box(1, -2.0f, 2.0f), config, 0);
  auto env = rl::make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, rl::AutoReset::kSameStep);
  agent.begin(env, 0);
  while (agent.env_steps() < 1002) agent.step(env);  // past the first (comparing) updates
  if (agent.uses_closed_form_gradient() != config.closed_form_gradient) {
    state.SkipWithError("the closed form was not taken as asked");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent.update());
    benchmark::DoNotOptimize(agent.update());
  }
}
BENCHMARK(BM_Td3Update)
    ->ArgsProduct({{0, 1}, {64, 256}})
    ->ArgNames({"closed_form", "width"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
