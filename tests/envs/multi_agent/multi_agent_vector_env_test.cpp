// The multi-agent vector env: seeds, one row per agent of every env, and both
// autoreset rules.
#include "rl/multi_agent_vector_env.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "envs/multi_agent/coop_goal.hpp"
#include "envs/registry.hpp"
#include "rl/random.hpp"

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
  EXPECT_EQ(vector.finished_episodes()[0].episode_return, 2.0) << "the team's: 1 to each agent";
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

MultiAgentVectorEnv two_fields() {
  std::vector<std::unique_ptr<MultiAgentEnv>> envs;
  for (int e = 0; e < 2; ++e) {
    envs.push_back(make_multi_agent("Foraging-5x5-2p-1f-v3", {{"truncate_at_limit", "true"}}));
  }
  return MultiAgentVectorEnv(std::move(envs), AutoReset::kSameStep);
}

std::vector<int> random_joint_action(Rng& rng, int rows) {
  std::vector<int> actions(static_cast<std::size_t>(rows));
  for (int& a : actions) a = uniform_int(rng, 6);
  return actions;
}

TEST(MultiAgentVectorEnv_Unit, KeepsAnEndedEpisodesLastMasksAndRestoresItsStateExactly) {
  auto vector = two_fields();
  auto single = make_multi_agent("Foraging-5x5-2p-1f-v3", {{"truncate_at_limit", "true"}});
  vector.reset(3);
  single->reset(3);
  Rng rng(8);
  std::stringstream saved;
  std::vector<std::vector<int>> after_save;
  int ended = 0;
  for (int step = 0; step < 240; ++step) {
    const auto actions = random_joint_action(rng, 4);
    vector.step(actions);
    const auto status = single->step({actions[0], actions[1]});  // env 0, in lockstep
    if (status.done()) {
      ++ended;
      EXPECT_TRUE((vector.final_action_masks().topRows(2) == single->action_masks()))
          << "step " << step;
      single->reset();
    }
    if (step == 119) vector.save(saved);
    if (step >= 120) after_save.push_back(actions);
  }
  EXPECT_GE(ended, 2);
  auto restored = two_fields();
  restored.load(saved);
  for (const auto& actions : after_save) restored.step(actions);
  EXPECT_TRUE((restored.observations() == vector.observations()));
  EXPECT_TRUE((restored.states() == vector.states()));
  EXPECT_EQ(restored.steps(), vector.steps());
  std::stringstream bad("multi_agent_vector_env 3 2 0");
  EXPECT_THROW(restored.load(bad), std::runtime_error) << "three envs, not two";
}

}  // namespace
}  // namespace rl
