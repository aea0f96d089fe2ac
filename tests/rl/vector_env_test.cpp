#include "rl/vector_env.hpp"

#include <gtest/gtest.h>

#include "envs/classic_control/cart_pole.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

// Two CartPoles, env 0 placed one push from falling over.
VectorEnv<int> two_carts(AutoReset mode) {
  auto vec = make_vector_env<int>("CartPole-v1", {}, 2, mode);
  vec.reset(10);
  vec.env(0).set_state({2.399, 1.0, 0, 0});
  return vec;
}

TEST(VectorEnv_Unit, ObservationsAreOneContiguousBuffer) {
  auto vec = make_vector_env<int>("CartPole-v1", {}, 3, AutoReset::kSameStep);
  const auto& obs = vec.reset(4);
  EXPECT_EQ(obs.rows(), 3);
  EXPECT_EQ(obs.cols(), 4);
  EXPECT_EQ(&obs(1, 0), obs.data() + 4) << "row-major, rows back to back";
  // Env i is seeded seed + i.
  CartPole single;
  const auto first = single.reset(4 + 2);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(obs(2, j), first[j]);
}

TEST(VectorEnv_Unit, NextStepAutoresetReturnsTheFinalObservationThenResets) {
  auto vec = two_carts(AutoReset::kNextStep);
  vec.step({1, 1});
  EXPECT_TRUE(vec.terminated(0));
  EXPECT_GT(vec.observations()(0, 0), 2.4f) << "the step that ends returns the last observation";
  ASSERT_EQ(vec.finished_episodes().size(), 1u);
  EXPECT_EQ(vec.finished_episodes()[0].length, 1);
  const auto steps_before = vec.total_steps();
  vec.step({0, 0});
  EXPECT_FALSE(vec.terminated(0));
  EXPECT_EQ(vec.rewards()[0], 0.0f) << "the reset step pays nothing";
  EXPECT_LE(std::abs(vec.observations()(0, 0)), 0.05f) << "a fresh first observation";
  EXPECT_EQ(vec.total_steps(), steps_before + 1) << "the reset step is not an env step";
}

TEST(VectorEnv_Unit, SameStepAutoresetKeepsTheFinalObservation) {
  auto vec = two_carts(AutoReset::kSameStep);
  vec.step({1, 1});
  EXPECT_TRUE(vec.terminated(0));
  EXPECT_FALSE(vec.done(1));
  EXPECT_GT(vec.final_observations()(0, 0), 2.4f);
  EXPECT_LE(std::abs(vec.observations()(0, 0)), 0.05f) << "already reset";
  EXPECT_EQ(vec.rewards()[0], 1.0f);
}

TEST(VectorEnv_Unit, TruncationIsReportedApartFromTermination) {
  auto vec =
      make_vector_env<int>("CartPole-v1", {{"max_episode_steps", "3"}}, 2, AutoReset::kSameStep);
  vec.reset(0);
  for (int i = 0; i < 3; ++i) vec.step({i % 2, (i + 1) % 2});
  EXPECT_TRUE(vec.truncated(0));
  EXPECT_FALSE(vec.terminated(0));
  EXPECT_EQ(vec.finished_episodes().size(), 2u);
  EXPECT_EQ(vec.finished_episodes()[0].episode_return, 3.0);
}

TEST(VectorEnv_Unit, WrongActionCountIsAnError) {
  auto vec = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  vec.reset(0);
  EXPECT_THROW(vec.step({0}), std::invalid_argument);
  EXPECT_THROW(make_vector_env<int>("CartPole-v1", {}, 0, AutoReset::kSameStep),
               std::invalid_argument);
}

}  // namespace
}  // namespace rl
