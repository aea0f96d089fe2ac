// Cost of a hyperparameter study's bookkeeping: one TPE suggestion over a
// four-parameter space (log float, float, int on a step, categorical) after a
// given number of finished trials (1,000 is the figure to quote). Each
// parameter builds two Parzen estimators and scores 24 candidates against
// every finished trial's kernel, so the time grows linearly with the trials.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rl/study/sampler.hpp"

namespace {

using rl::study::Direction;

rl::study::SearchSpace four_dimensions() {
  return rl::study::parse_search_space(R"(
lr: {type: float, low: 1.0e-5, high: 0.1, log: true}
x: {type: float, low: -2, high: 2}
n: {type: int, low: 2000, high: 20000, step: 1000}
optimizer: {type: categorical, choices: [sgd, adam, rmsprop, adagrad]}
)",
                                       "bench");
}

void BM_TpeSuggest(benchmark::State& state) {
  const auto space = four_dimensions();
  rl::Rng rng(0);
  std::vector<rl::study::Trial> history;
  for (int i = 0; i < state.range(0); ++i) {
    rl::study::Trial trial;
    trial.number = i;
    trial.params = rl::study::RandomSampler().sample(space, history, Direction::kMinimize, rng);
    trial.state = rl::study::TrialState::kComplete;
    trial.value = std::pow(std::log10(trial.params["lr"].get<double>()) + 2.5, 2) +
                  std::pow(trial.params["x"].get<double>() - 0.7, 2) + rl::uniform01(rng);
    history.push_back(trial);
  }
  const rl::study::TpeSampler sampler;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sampler.sample(space, history, Direction::kMinimize, rng));
  }
}

BENCHMARK(BM_TpeSuggest)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
