// Tile coding and linear Sarsa(lambda): which cells an input activates, the
// update on a hand-made step, saving and loading, and MountainCar-v0 solved.
#include "agents/linear/tile_sarsa.hpp"

#include <gtest/gtest.h>

#include <set>

#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

TEST(TileCoder_Unit, OneCellPerTilingAndNeighboursShareSome) {
  TileCoder coder(Eigen::Vector2d(-1.2, -0.07), Eigen::Vector2d(0.6, 0.07), 8, 8);
  EXPECT_EQ(coder.features(), 8 * 9 * 9);
  std::int64_t a[8], b[8], far[8];
  const float x[2] = {-0.5f, 0.01f}, near_x[2] = {-0.49f, 0.01f}, far_x[2] = {0.5f, -0.06f};
  coder.active(x, a);
  coder.active(near_x, b);
  coder.active(far_x, far);
  std::set<std::int64_t> cells_a(a, a + 8), cells_b(b, b + 8), cells_far(far, far + 8);
  EXPECT_EQ(cells_a.size(), 8u) << "one distinct cell per tiling";
  for (int k = 0; k < 8; ++k) {
    EXPECT_GE(a[k], k * 81);
    EXPECT_LT(a[k], (k + 1) * 81) << "tiling k owns cells [81k, 81(k+1))";
  }
  int shared = 0, shared_far = 0;
  for (int k = 0; k < 8; ++k) shared += a[k] == b[k], shared_far += a[k] == far[k];
  EXPECT_GT(shared, 4) << "a step of 0.01 (1/22 of a tile) stays in most cells";
  EXPECT_LT(shared, 8) << "...but not all: the tilings are shifted";
  EXPECT_EQ(shared_far, 0);
  const float outside[2] = {5.0f, 1.0f}, corner[2] = {0.6f, 0.07f};
  std::int64_t c[8], d[8];
  coder.active(outside, c);
  coder.active(corner, d);
  EXPECT_EQ(std::vector<std::int64_t>(c, c + 8), std::vector<std::int64_t>(d, d + 8))
      << "inputs are clamped to the box";
  EXPECT_THROW(TileCoder(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 8, 8),
               std::invalid_argument);
}

TEST(TileSarsa_Unit, OneTerminalStepMovesTheActiveWeightsByAlphaDelta) {
  // A one-step episode from just below the goal: reward -1,
  // terminal, so delta = -1 - 0 and each of the 8 active weights of the taken
  // action moves by (0.5 / 8) * -1; Q of that action becomes -0.5.
  // An env whose every episode is one step into the goal.
  struct AtTheGoal : Env<Eigen::VectorXf, int> {
    AtTheGoal()
        : Env("AtTheGoal", Box(Eigen::Vector2f(-1.2f, -0.07f), Eigen::Vector2f(0.6f, 0.07f)),
              Discrete(3)) {}
    void do_reset(std::optional<std::uint64_t>, Eigen::Ref<Eigen::VectorXf> out) override {
      out << 0.45f, 0.05f;
    }
    StepStatus do_step(const int&, Eigen::Ref<Eigen::VectorXf> out) override {
      out << 0.5f, 0.05f;
      return {-1.0, true, false};
    }
  } goal;
  TileSarsaConfig config;
  TileSarsa agent(make_tile_coder(config, goal.observation_space()), 3, config, 0);
  const auto record = agent.train_episode(goal);
  EXPECT_TRUE(record.terminated);
  const float start[2] = {0.45f, 0.05f};
  const auto q = agent.values(start);
  int moved = 0;
  for (int a = 0; a < 3; ++a) moved += std::abs(q[a] + 0.5) < 1e-12;
  EXPECT_EQ(moved, 1) << q.transpose();
  EXPECT_EQ((q.array() == 0).count(), 2) << "the other actions are untouched";
}

TEST(TileSarsa_Unit, ATimeOutIsAFailureOnlyWithATimeoutPenalty) {
  // One step that the time limit cuts: without a penalty it bootstraps from
  // the next state (all zeros here), so Q moves by alpha * -1; with a penalty
  // of 9 it is terminal and costs 10.
  struct CutShort : Env<Eigen::VectorXf, int> {
    CutShort() : Env("CutShort", Box(2, -1.f, 1.f), Discrete(2)) {}
    void do_reset(std::optional<std::uint64_t>, Eigen::Ref<Eigen::VectorXf> out) override {
      out << 0.1f, 0.1f;
    }
    StepStatus do_step(const int&, Eigen::Ref<Eigen::VectorXf> out) override {
      out << 0.9f, 0.9f;
      return {-1.0, false, true};
    }
  } env;
  const float start[2] = {0.1f, 0.1f};
  for (const double penalty : {0.0, 9.0}) {
    TileSarsaConfig config;
    config.timeout_penalty = penalty;
    TileSarsa agent(make_tile_coder(config, env.observation_space()), 2, config, 0);
    agent.train_episode(env);
    EXPECT_NEAR(agent.values(start).minCoeff(), 0.5 * (-1.0 - penalty), 1e-12) << penalty;
  }
}

TEST(TileSarsa_Unit, SavesAndLoadsItsWeightsAndRejectsAnotherTiling) {
  auto env = make_env<Eigen::VectorXf, int>("MountainCar-v0");
  TileSarsaConfig config;
  TileSarsa agent(make_tile_coder(config, env->observation_space()), 3, config, 1);
  for (int e = 0; e < 5; ++e)
    agent.train_episode(*env, e == 0 ? std::optional<std::uint64_t>(1) : std::nullopt);
  const auto path = testing::scratch_path("tile_sarsa_test", "weights.txt");
  agent.save(path);
  TileSarsa copy(make_tile_coder(config, env->observation_space()), 3, config, 2);
  copy.load(path);
  EXPECT_EQ(copy.weights(), agent.weights());
  TileSarsaConfig other = config;
  other.tiles = 10;
  TileSarsa different(make_tile_coder(other, env->observation_space()), 3, other, 2);
  EXPECT_THROW(different.load(path), std::runtime_error);
}

TEST(TileSarsa_Learning, SolvesMountainCarWithAFixedSeed) {
  // The textbook settings, 600 episodes (about 0.1 s): the greedy policy
  // averages better than Gymnasium's -110 over 100 fresh episodes, with
  // replacing traces and with true online Sarsa(lambda)'s dutch traces.
  auto env = make_env<Eigen::VectorXf, int>("MountainCar-v0");
  for (const char* trace : {"replacing", "dutch"}) {
    TileSarsaConfig config;
    config.trace = trace;
    TileSarsa agent(make_tile_coder(config, env->observation_space()), 3, config, 4);
    for (int e = 0; e < 600; ++e) {
      agent.train_episode(*env, e == 0 ? std::optional<std::uint64_t>(4) : std::nullopt);
    }
    const auto result = evaluate<Eigen::VectorXf, int>(
        *env, 100, 1000, [&](const Eigen::VectorXf& obs) { return agent.greedy(obs.data()); });
    EXPECT_GT(mean_std(result.returns).mean, -110.0) << trace;
  }
}

}  // namespace
}  // namespace rl
