// SAC's and TD3's updates, pinned to one core and one thread:
//   taskset -c 0 build/tests/bench/rl_bench --benchmark_filter='SacUpdate|Td3Update'
// Each runs two width x width critics and a width x width actor on
// Pendulum-v1's sizes (3 observations, 1 action) at batch 256, the gradients
// through autograd (closed_form 0) or in closed form (1:
// agents/actor_critic/sac_closed_form.hpp, td3_closed_form.hpp). Width 64 is
// the shipped Pendulum configs'; 256 is Stable-Baselines3's SAC default.
//   BM_SacUpdate/<closed form>/<width>: one update (sample a batch; the
//   temperature's, the critics' and the actor's gradients and Adam steps; the
//   Polyak target update).
//   BM_Td3Update/<closed form>/<width>: two updates, as TD3 takes them (each
//   samples a batch and steps the critics; the second also steps the actor
//   and moves the targets).
#include <benchmark/benchmark.h>

#include "agents/actor_critic/sac.hpp"
#include "agents/actor_critic/td3.hpp"
#include "agents/torch_runtime.hpp"
#include "envs/registry.hpp"

namespace {

/// Times `updates_per_iteration` of Agent's updates past its first (comparing) ones.
template <class Agent, class AgentConfig>
void time_updates(benchmark::State& state, int updates_per_iteration) {
  rl::set_torch_threads(1);
  AgentConfig config;
  config.closed_form_gradient = state.range(0) != 0;
  const int width = static_cast<int>(state.range(1));
  config.hidden = {width, width};
  config.batch_size = 256;
  config.learning_starts = 1000;
  Agent agent(3, rl::Box(1, -2.0f, 2.0f), config, 0);
  auto env = rl::make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, rl::AutoReset::kSameStep);
  agent.begin(env, 0);
  while (agent.env_steps() < 1002) agent.step(env);  // past the first (comparing) updates
  if (agent.uses_closed_form_gradient() != config.closed_form_gradient) {
    state.SkipWithError("the closed form was not taken as asked");
    return;
  }
  for (auto _ : state) {
    for (int k = 0; k < updates_per_iteration; ++k) benchmark::DoNotOptimize(agent.update());
  }
}

void BM_SacUpdate(benchmark::State& state) { time_updates<rl::Sac, rl::SacConfig>(state, 1); }
void BM_Td3Update(benchmark::State& state) { time_updates<rl::Td3, rl::Td3Config>(state, 2); }

BENCHMARK(BM_SacUpdate)
    ->ArgsProduct({{0, 1}, {64, 256}})
    ->ArgNames({"closed_form", "width"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Td3Update)
    ->ArgsProduct({{0, 1}, {64, 256}})
    ->ArgNames({"closed_form", "width"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
