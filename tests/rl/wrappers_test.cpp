#include "rl/wrappers.hpp"

#include <gtest/gtest.h>

#include "envs/classic_control/cart_pole.hpp"
#include "envs/toy_text/frozen_lake.hpp"

namespace rl {
namespace {

std::unique_ptr<DiscreteEnv> deterministic_lake() {
  FrozenLakeParams params;
  params.desc = FrozenLake::map_4x4();
  params.is_slippery = false;
  return std::make_unique<FrozenLake>(params);
}

TEST(ScaleObservation_Unit, ScalesObservationsAndTheirSpace) {
  Eigen::VectorXf scale(4);
  scale << 2.0f, 0.5f, 10.0f, 1.0f;
  CartPole plain;
  ScaleObservation<int> scaled(std::make_unique<CartPole>(), scale);
  const Eigen::VectorXf first = plain.reset(3);
  EXPECT_TRUE(scaled.reset(3).isApprox(first.cwiseProduct(scale)));
  const auto a = plain.step(1), b = scaled.step(1);
  EXPECT_TRUE(b.observation.isApprox(a.observation.cwiseProduct(scale)));
  EXPECT_EQ(a.reward, b.reward);
  const auto& box = std::get<Box>(scaled.observation_space());
  const auto& inner = std::get<Box>(plain.observation_space());
  EXPECT_FLOAT_EQ(box.high[0], inner.high[0] * 2.0f);
  EXPECT_FLOAT_EQ(box.low[2], inner.low[2] * 10.0f);
  Eigen::VectorXf bad = scale;
  bad[1] = 0.0f;
  EXPECT_THROW(ScaleObservation<int>(std::make_unique<CartPole>(), bad), std::invalid_argument);
  EXPECT_THROW(ScaleObservation<int>(std::make_unique<CartPole>(), Eigen::VectorXf::Ones(3)),
               std::invalid_argument);
}

TEST(TimeLimit_Unit, TruncatesWithoutTerminating) {
  TimeLimit<int, int> env(deterministic_lake(), 3);
  env.reset(0);
  // Walking Left from the start bumps into the wall forever.
  EXPECT_FALSE(env.step(FrozenLake::kLeft).done());
  EXPECT_FALSE(env.step(FrozenLake::kLeft).done());
  const auto last = env.step(FrozenLake::kLeft);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_THROW(env.step(FrozenLake::kLeft), ResetNeeded);
  env.reset();
  EXPECT_EQ(env.elapsed_steps(), 0);
  EXPECT_FALSE(env.step(FrozenLake::kLeft).done());
}

TEST(TimeLimit_Unit, TerminationBeforeTheLimitIsNotTruncation) {
  TimeLimit<int, int> env(deterministic_lake(), 100);
  env.reset(0);
  const auto step = env.step(FrozenLake::kDown);  // 0 -> 4
  EXPECT_FALSE(step.done());
  const auto into_hole = env.step(FrozenLake::kRight);  // 4 -> 5, a hole
  EXPECT_TRUE(into_hole.terminated);
  EXPECT_FALSE(into_hole.truncated);
}

TEST(TimeLimit_Unit, RejectsNonPositiveLimitAndForwardsState) {
  EXPECT_THROW((TimeLimit<int, int>(deterministic_lake(), 0)), std::invalid_argument);
  TimeLimit<int, int> env(deterministic_lake(), 10);
  EXPECT_EQ(env.max_episode_steps(), 10);
  env.reset(0);
  env.set_state({6});
  EXPECT_EQ(env.state(), std::vector<double>{6});
  EXPECT_NE(env.model(), nullptr);
  EXPECT_NE(dynamic_cast<const FrozenLake*>(&env.unwrapped()), nullptr);
}

TEST(EpisodeStatistics_Unit, RecordsReturnsAndLengths) {
  EpisodeStatistics<int, int> env(std::make_unique<TimeLimit<int, int>>(deterministic_lake(), 100),
                                  2);
  for (int episode = 0; episode < 3; ++episode) {
    env.reset(0);
    for (int a : {2, 2, 1, 1, 1, 2}) env.step(a);  // the shortest path to the goal
  }
  ASSERT_TRUE(env.last_episode().has_value());
  EXPECT_DOUBLE_EQ(env.last_episode()->episode_return, 1.0);
  EXPECT_EQ(env.last_episode()->length, 6);
  EXPECT_TRUE(env.last_episode()->terminated);
  EXPECT_EQ(env.episodes_finished(), 3);
  EXPECT_EQ(env.recent().size(), 2u) << "the window keeps only the last two";
}

TEST(Wrapper_Unit, RejectsNull) {
  EXPECT_THROW((TimeLimit<int, int>(nullptr, 5)), std::invalid_argument);
}

}  // namespace
}  // namespace rl
