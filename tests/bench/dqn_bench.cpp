// DQN's costs, pinned to one core and one thread:
//   taskset -c 0 build/tests/bench/rl_bench --benchmark_filter=Dqn
// BM_DqnUpdate/<closed form> is one gradient step (sample, Double-DQN targets,
// Huber loss, backward, clipping, Adam) of a 4-128-128-2 network at batch 64,
// its gradient through autograd (0) or in closed form (1,
// agents/value_based/dqn_closed_form.hpp). BM_DqnUpdateGemms is the same
// step's matrix products alone, at its shapes (three forward passes, the
// weight and input gradients of one backward pass): the arithmetic limit
// the step is measured against, with its FLOP rate as a counter.
// BM_RainbowUpdate is the same step with every Rainbow component on (C51 with
// 51 atoms, noisy layers, dueling, prioritized replay, 3-step returns, Double
// DQN), then with each one off in turn: what each component costs.
#include <benchmark/benchmark.h>

#include "agents/torch_runtime.hpp"
#include "agents/value_based/dqn.hpp"
#include "envs/registry.hpp"
#include "mlp_gemms.hpp"

namespace {

rl::DqnConfig bench_config() {
  rl::DqnConfig config;
  config.hidden = {128, 128};
  config.batch_size = 64;
  config.learning_starts = 1000000;  // collect without learning while filling the buffer
  return config;
}

void BM_DqnUpdate(benchmark::State& state) {
  rl::set_torch_threads(1);
  auto config = bench_config();
  config.closed_form_gradient = state.range(0) != 0;
  rl::Dqn agent(4, 2, config, 0);
  auto env = rl::make_vector_env<int>("CartPole-v1", {}, 4, rl::AutoReset::kSameStep);
  agent.begin(env, 0);
  for (int i = 0; i < 500; ++i) agent.step(env);
  agent.update();  // the first update compares the closed form with autograd
  if (agent.uses_closed_form_gradient() != config.closed_form_gradient) {
    state.SkipWithError("the closed form was not taken as asked");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(agent.update());
}
BENCHMARK(BM_DqnUpdate)->DenseRange(0, 1)->ArgName("closed_form")->Unit(benchmark::kMicrosecond);

void BM_DqnUpdateGemms(benchmark::State& state) {
  const auto config = bench_config();
  std::vector<std::int64_t> widths{4};
  for (const int h : config.hidden) widths.push_back(h);
  widths.push_back(2);
  // The online, online-next and target passes, then one backward pass.
  std::vector<rl::bench::MlpGemms> network{{widths, config.batch_size, 3}};
  rl::bench::time_gemms(state, network);
}
BENCHMARK(BM_DqnUpdateGemms)->Unit(benchmark::kMicrosecond);

const char* const kRainbowVariants[] = {"all on", "c51 off", "noisy off", "dueling off",
                                        "prioritized off"};

void BM_RainbowUpdate(benchmark::State& state) {
  rl::set_torch_threads(1);
  auto config = bench_config();
  config.distributional = "c51";
  config.v_min = 0;
  config.v_max = 100;
  config.noisy = true;
  config.dueling = true;
  config.prioritized = true;
  config.n_step = 3;
  switch (state.range(0)) {
    case 1:
      config.distributional = "none";
      break;
    case 2:
      config.noisy = false;
      break;
    case 3:
      config.dueling = false;
      break;
    case 4:
      config.prioritized = false;
      break;
    default:
      break;
  }
  state.SetLabel(kRainbowVariants[state.range(0)]);
  rl::Dqn agent(4, 2, config, 0);
  auto env = rl::make_vector_env<int>("CartPole-v1", {}, 4, rl::AutoReset::kSameStep);
  agent.begin(env, 0);
  for (int i = 0; i < 500; ++i) agent.step(env);
  for (auto _ : state) benchmark::DoNotOptimize(agent.update());
}
BENCHMARK(BM_RainbowUpdate)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

// Acting and storing only: one vector step of 4 envs at epsilon 1 and 0.
void BM_DqnCollect(benchmark::State& state) {
  rl::set_torch_threads(1);
  auto config = bench_config();
  config.epsilon = rl::Schedule::linear(static_cast<double>(state.range(0)),
                                        static_cast<double>(state.range(0)), 1, "step");
  config.gradient_steps = 0;  // however long the benchmark runs, it never learns
  rl::Dqn agent(4, 2, config, 0);
  auto env = rl::make_vector_env<int>("CartPole-v1", {}, 4, rl::AutoReset::kSameStep);
  agent.begin(env, 0);
  for (auto _ : state) agent.step(env);
  state.SetItemsProcessed(state.iterations() * 4);
}
BENCHMARK(BM_DqnCollect)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
