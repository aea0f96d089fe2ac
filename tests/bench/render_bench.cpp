// What watching costs: one env frame drawn (render()), and one frame drawn
// and encoded into both videos RecordVideo writes (MP4 and the shrunk GIF).
// Training never draws, so none of this is in the training figures. Run pinned:
//   taskset -c 0 build/tests/bench/rl_bench --benchmark_filter='Render|Film'
#include <benchmark/benchmark.h>

#include <filesystem>

#include "envs/registry.hpp"
#include "rl/render/record_video.hpp"

namespace {

/// An env a few steps into an episode, so that every part of it is drawn.
std::unique_ptr<rl::AnyEnv> started(const char* id) {
  auto env = rl::make(id);
  env->reset_flat(0);
  return env;
}

void BM_Render(benchmark::State& state, const char* id) {
  const auto env = started(id);
  for (auto _ : state) {
    auto frame = env->render();
    benchmark::DoNotOptimize(frame.pixels.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_RenderTeam(benchmark::State& state, const char* id) {
  auto env = rl::make_multi_agent(id);
  env->reset(0);
  for (auto _ : state) {
    auto frame = env->render();
    benchmark::DoNotOptimize(frame.pixels.data());
  }
  state.SetItemsProcessed(state.iterations());
}

/// Frames drawn and added to an MP4 and a GIF, as --video does at every step.
void BM_Film(benchmark::State& state, const char* id) {
  const auto env = started(id);
  const auto folder = std::filesystem::temp_directory_path() / "rl_bench_film";
  rl::EpisodeRecorder recorder({folder, id, 1});
  recorder.start(*env);
  for (auto _ : state) recorder.step(*env, /*done=*/false);
  recorder.close();
  std::filesystem::remove_all(folder);
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(BM_Render, CartPole, "CartPole-v1");
BENCHMARK_CAPTURE(BM_Render, MountainCar, "MountainCar-v0");
BENCHMARK_CAPTURE(BM_Render, WindyMountainCar, "WindyMountainCar-v0");
BENCHMARK_CAPTURE(BM_Render, Pendulum, "Pendulum-v1");
BENCHMARK_CAPTURE(BM_Render, Acrobot, "Acrobot-v1");
BENCHMARK_CAPTURE(BM_Render, LunarLander, "LunarLander-v3");
BENCHMARK_CAPTURE(BM_Render, FrozenLake4x4, "FrozenLake-v1");
BENCHMARK_CAPTURE(BM_Render, FrozenLake8x8, "FrozenLake8x8-v1");
BENCHMARK_CAPTURE(BM_Render, StockTrading, "StockTrading-v0");
BENCHMARK_CAPTURE(BM_Render, WorkshopStockTrading, "WorkshopStockTrading-v0");
BENCHMARK_CAPTURE(BM_RenderTeam, CoopGoal, "CoopGoal-v0");
BENCHMARK_CAPTURE(BM_RenderTeam, Foraging8x8, "Foraging-8x8-2p-2f-coop-v3");
BENCHMARK_CAPTURE(BM_Film, CartPole, "CartPole-v1");
BENCHMARK_CAPTURE(BM_Film, LunarLander, "LunarLander-v3");
BENCHMARK_CAPTURE(BM_Film, FrozenLake4x4, "FrozenLake-v1");

}  // namespace
