// PPO's costs on CartPole's shapes (4 observations, 2 actions, 64-64 tanh actor
// and critic, minibatches of 256), pinned to one core and one thread:
//   taskset -c 0 build/tests/bench/rl_bench --benchmark_filter=Ppo
// BM_PpoMinibatchGradient: one minibatch's loss gradient, through autograd
// (arg 0) or in closed form (arg 1); BM_PpoMinibatchGemms: its matrix
// products alone, the arithmetic limit; BM_PpoOptimizerStep: clipping and Adam on
// the flat parameters; BM_PpoSelect: gathering a shuffled minibatch;
// BM_PpoCollect: one rollout of 8 envs x 32 steps (sampling, storing, values).
#include <benchmark/benchmark.h>

#include "agents/policy_gradient/ppo.hpp"
#include "agents/torch_runtime.hpp"
#include "envs/registry.hpp"
#include "mlp_gemms.hpp"

namespace {

// Exposes one minibatch's gradient and step.
class BenchPpo : public rl::Ppo {
 public:
  using Ppo::Ppo;
  void gradient_on(const rl::RolloutBatch& batch, bool closed_form) {
    rl::UpdateStats stats;
    if (closed_form) {
      fast_->gradient(batch, closed_form_loss(), stats);
    } else {
      const auto loss = compute_loss(batch, stats);
      flat_->zero_grad();
      loss.backward();
    }
  }
  void step() { apply_gradient(); }
  rl::RolloutBuffer& rollout() { return *rollout_; }
};

rl::PpoConfig cartpole_config() {
  rl::PpoConfig config;
  config.n_steps = 32;
  config.batch_size = 256;
  return config;
}

// An agent whose rollout of 8 x 32 CartPole steps has been collected.
struct CollectedAgent {
  rl::VectorEnv<int> env = rl::make_vector_env<int>("CartPole-v1", {}, 8, rl::AutoReset::kSameStep);
  BenchPpo agent{4, env.single_action_space(), cartpole_config(), 0};
  CollectedAgent() {
    rl::set_torch_threads(1);
    agent.begin(env, 0);
    agent.collect(env);
    agent.rollout().compute_advantages(0.98, 0.8);
  }
};

void BM_PpoMinibatchGradient(benchmark::State& state) {
  CollectedAgent collected;
  const auto batch = collected.agent.rollout().all();
  for (auto _ : state) collected.agent.gradient_on(batch, state.range(0) == 1);
}
BENCHMARK(BM_PpoMinibatchGradient)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The same minibatch's matrix products alone (one forward and one backward
// pass of the actor, 4-64-64-2, and of the critic, 4-64-64-1): the arithmetic
// limit BM_PpoMinibatchGradient/1 is measured against.
void BM_PpoMinibatchGemms(benchmark::State& state) {
  const auto config = cartpole_config();
  std::vector<std::int64_t> actor{4}, critic{4};
  for (const int h : config.hidden) {
    actor.push_back(h);
    critic.push_back(h);
  }
  actor.push_back(2);
  critic.push_back(1);
  std::vector<rl::bench::MlpGemms> networks{{actor, config.batch_size, 1},
                                            {critic, config.batch_size, 1}};
  rl::bench::time_gemms(state, networks);
}
BENCHMARK(BM_PpoMinibatchGemms)->Unit(benchmark::kMicrosecond);

void BM_PpoOptimizerStep(benchmark::State& state) {
  CollectedAgent collected;
  collected.agent.gradient_on(collected.agent.rollout().all(), true);
  for (auto _ : state) collected.agent.step();
}
BENCHMARK(BM_PpoOptimizerStep)->Unit(benchmark::kMicrosecond);

void BM_PpoSelect(benchmark::State& state) {
  CollectedAgent collected;
  const auto order = torch::randperm(256, torch::kLong);
  for (auto _ : state) benchmark::DoNotOptimize(collected.agent.rollout().select(order));
}
BENCHMARK(BM_PpoSelect)->Unit(benchmark::kMicrosecond);

void BM_PpoCollect(benchmark::State& state) {
  rl::set_torch_threads(1);
  auto env = rl::make_vector_env<int>("CartPole-v1", {}, 8, rl::AutoReset::kSameStep);
  rl::Ppo agent(4, env.single_action_space(), cartpole_config(), 0);
  agent.begin(env, 0);
  for (auto _ : state) agent.collect(env);
  state.SetItemsProcessed(state.iterations() * 8 * 32);
}
BENCHMARK(BM_PpoCollect)->Unit(benchmark::kMicrosecond);

}  // namespace
