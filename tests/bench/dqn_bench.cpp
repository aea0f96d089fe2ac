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
  rl::set_torch_threads(1);
  const auto config = bench_config();
  const std::int64_t rows = config.batch_size;
  std::vector<std::int64_t> widths{4};
  for (const int h : config.hidden) widths.push_back(h);
  widths.push_back(2);
  const auto layers = widths.size() - 1;
  std::vector<torch::Tensor> weights, biases, activations, weight_grads, input_grads;
  activations.push_back(torch::randn({rows, widths[0]}));
  for (std::size_t k = 0; k < layers; ++k) {
    weights.push_back(torch::randn({widths[k + 1], widths[k]}));
    biases.push_back(torch::randn({widths[k + 1]}));
    activations.push_back(torch::empty({rows, widths[k + 1]}));
    weight_grads.push_back(torch::empty({widths[k + 1], widths[k]}));
    input_grads.push_back(torch::empty({rows, widths[k]}));
  }
  double flops = 0;
  for (std::size_t k = 0; k < layers; ++k) {
    const double layer = 2.0 * static_cast<double>(rows * widths[k] * widths[k + 1]);
    flops += 3 * layer;         // the online, online-next and target passes
    flops += layer;             // the weight gradient
    if (k > 0) flops += layer;  // the input gradient (none for the observations)
  }
  const auto forward = [&] {
    for (std::size_t k = 0; k < layers; ++k) {
      at::addmm_out(activations[k + 1], biases[k], activations[k], weights[k].t());
    }
  };
  for (auto _ : state) {
    for (int pass = 0; pass < 3; ++pass) forward();
    for (std::size_t k = layers; k-- > 0;) {
      const auto& d_out = activations[k + 1];  // stands in for d loss / d output
      at::mm_out(weight_grads[k], d_out.t(), activations[k]);
      if (k > 0) at::mm_out(input_grads[k], d_out, weights[k]);
    }
    benchmark::DoNotOptimize(input_grads[1].data_ptr<float>());
  }
  state.counters["MFLOP"] = flops / 1e6;
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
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
