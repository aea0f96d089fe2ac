// The multi-agent vector env: seeds, one row per agent of every env, and both
// autoreset rules.
#include "rl/multi_agent_vector_env.hpp"

#include <gtest/gtest.h>

#include "envs/multi_agent/coop_goal.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

MultiAgentVectorEnv two_lakes(AutoReset mode) {
  std::vector<std::unique_ptr<MultiAgentEnv>> envs;
  for (int e = 0; e < 2; ++e) envs.push_back(make_multi_agent("CoopGoal-v0", {{"size", "3"}}));
  return MultiAgentVectorEnv(std::move(envs), mode);
}

/// Puts env e's agents next to its goal at (1, 1): from (1, 0) and (0, 1),
/// Right and Down meet on it.
void beside_the_goal(MultiAgentVectorEnv& vector, int e) {
  dynamic_cast<CoopGoal&>(vector.env(e)).set_state({1, 0, 0, 1, 1, 1, 0, 0});
}

TEST(MultiAgentVectorEnv_Unit, ResetsEnvEWithSeedPlusEOneRowPerAgent) {
  auto vector = two_lakes(AutoReset::kSameStep);
  vector.reset(10);
  for (int e = 0; e < 2; ++e) {
    auto single = make_multi_agent("CoopGoal-v0", {{"size", "3"}});
    single->reset(10 + e);
    EXPECT_TRUE((vector.observations().middleRows(2 * e, 2) == single->observations()));
    EXPECT_TRUE((vector.states().row(e) == single->global_state().transpose()));
  }
  EXPECT_EQ(vector.action_masks().rows(), 4);
  EXPECT_THROW(vector.step({0, 0, 0}), std::invalid_argument);
  const auto steps = vector.steps();
  EXPECT_THROW(vector.step({0, 0, 0, 9}), std::invalid_argument);
  EXPECT_EQ(vector.steps(), steps) << "a bad action steps no env";
}

TEST(MultiAgentVectorEnv_Unit, SameStepResetsAtOnceAndKeepsTheLastObservations) {
  auto vector = two_lakes(AutoReset::kSameStep);
  vector.reset(0);
  beside_the_goal(vector, 0);
  auto& lake = dynamic_cast<CoopGoal&>(vector.env(0));
  vector.step({CoopGoal::kRight, CoopGoal::kDown, CoopGoal::kUp, CoopGoal::kUp});
  EXPECT_TRUE(vector.terminated(0));
  EXPECT_FALSE(vector.done(1));
  EXPECT_EQ(vector.rewards()(0, 0), 1.0);
  ASSERT_EQ(vector.finished_episodes().size(), 1u);
  EXPECT_EQ(vector.finished_episodes()[0].episode_return, 1.0);
  EXPECT_EQ(vector.finished_episodes()[0].length, 1);
  // Both agents on the goal at (1, 1) of a 3x3 grid: 0.5, 0.5 in the last observation.
  EXPECT_FLOAT_EQ(vector.final_observations()(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(vector.final_observations()(1, 1), 0.5f);
  EXPECT_FALSE(lake.all_on_goal()) << "already a new episode";
  EXPECT_TRUE((vector.observations().middleRows(0, 2) == lake.observations()));
}

TEST(MultiAgentVectorEnv_Unit, NextStepReturnsTheEndThenResetsOnTheFollowingStep) {
  auto vector = two_lakes(AutoReset::kNextStep);
  vector.reset(0);
  beside_the_goal(vector, 0);
  vector.step({CoopGoal::kRight, CoopGoal::kDown, CoopGoal::kUp, CoopGoal::kUp});
  EXPECT_TRUE(vector.terminated(0));
  EXPECT_FLOAT_EQ(vector.observations()(0, 0), 0.5f) << "the last observation";
  const auto steps = vector.steps();
  vector.step({CoopGoal::kRight, CoopGoal::kDown, CoopGoal::kUp, CoopGoal::kUp});
  EXPECT_FALSE(vector.done(0));
  EXPECT_EQ(vector.rewards()(0, 0), 0.0);
  EXPECT_EQ(vector.steps(), steps + 1) << "the reset step is not a step of env 0";
}

}  // namespace
}  // namespace rl
