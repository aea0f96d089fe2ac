// CoopGoal-v0, the workshop's two-agent task: its draws from numpy's
// default_rng, the team and the individual reward, walls, partial sight,
// the stay action, the registry's keywords and the multi-agent contract.
#include "envs/multi_agent/coop_goal.hpp"

#include <gtest/gtest.h>

#include "envs/registry.hpp"
#include "rl/multi_agent_env_checker.hpp"

namespace rl {
namespace {

TEST(CoopGoal_Reference, ResetDrawsTheGoalThenEachAgentAsNumpyWould) {
  // numpy.random.default_rng(7): integers(0, 25) = 23 for the goal, then
  // integers(0, 24) = 15 and integers(0, 23) = 15 into the cells left
  // (computed with numpy 1.24): cells 15 and 16.
  CoopGoal env;
  env.reset(7);
  EXPECT_EQ(env.goal(), 23);
  EXPECT_EQ(env.positions(), (std::vector<int>{15, 16}));
  const auto& obs = env.observations();
  // Agent 0 at (3, 0): itself, agent 1 at (3, 1), the goal at (4, 3), over 4.
  EXPECT_FLOAT_EQ(obs(0, 0), 0.75f);
  EXPECT_FLOAT_EQ(obs(0, 1), 0.0f);
  EXPECT_FLOAT_EQ(obs(0, 3), 0.25f);
  EXPECT_FLOAT_EQ(obs(0, 4), 1.0f);
  EXPECT_FLOAT_EQ(obs(0, 5), 0.75f);
  EXPECT_FLOAT_EQ(obs(1, 1), 0.25f) << "agent 1 sees itself first";
  EXPECT_FLOAT_EQ(obs(1, 3), 0.0f);
}

TEST(CoopGoal_Unit, TheTeamIsPaidOnlyWhenAllStandOnTheGoalTogether) {
  CoopGoal env;
  env.reset(0);
  // Agents at (2, 1) and (2, 3), goal at (2, 2).
  env.set_state({2, 1, 2, 3, 2, 2, 0, 0});
  auto status = env.step({CoopGoal::kRight, CoopGoal::kUp});
  EXPECT_FALSE(status.done());
  EXPECT_EQ(env.rewards()[0], 0.0) << "one agent on the goal earns nothing";
  status = env.step({CoopGoal::kLeft, CoopGoal::kDown});  // both leave: (2, 1), (2, 3)
  status = env.step({CoopGoal::kRight, CoopGoal::kLeft});
  EXPECT_TRUE(status.terminated);
  EXPECT_EQ(env.rewards()[0], 1.0);
  EXPECT_EQ(env.rewards()[1], 1.0);
}

TEST(CoopGoal_Unit, IndividualRewardsPayEachArrivalOnce) {
  CoopGoalParams params;
  params.team_reward = false;
  params.step_penalty = 0.01;
  CoopGoal env(params);
  env.reset(0);
  env.set_state({2, 1, 0, 0, 2, 2, 0, 0});
  env.step({CoopGoal::kRight, CoopGoal::kUp});
  EXPECT_DOUBLE_EQ(env.rewards()[0], 1.0 - 0.01);
  EXPECT_DOUBLE_EQ(env.rewards()[1], -0.01);
  env.step({CoopGoal::kLeft, CoopGoal::kUp});
  env.step({CoopGoal::kRight, CoopGoal::kUp});
  EXPECT_DOUBLE_EQ(env.rewards()[0], -0.01) << "a second arrival is not paid";
  EXPECT_FALSE(env.needs_reset());
}

TEST(CoopGoal_Unit, WallsBlockAndPartialSightHidesTheGoal) {
  CoopGoalParams params;
  params.map = "..#/.../...";
  params.partial = true;
  params.stay = true;
  CoopGoal env(params);
  EXPECT_EQ(env.action_space().n, 5);
  env.reset(1);
  env.set_state({0, 1, 2, 2, 1, 0, 0, 0});
  env.step({CoopGoal::kRight, CoopGoal::kStay});  // into the wall at (0, 2)
  EXPECT_EQ(env.positions()[0], 1);
  EXPECT_EQ(env.positions()[1], 8);
  EXPECT_FLOAT_EQ(env.observations()(0, 4), 0.5f) << "agent 0 sees the goal's row";
  EXPECT_FLOAT_EQ(env.observations()(1, 4), -1.0f) << "agent 1 does not";
  EXPECT_FLOAT_EQ(env.observations()(1, 2), -1.0f) << "nor agent 0";
  EXPECT_FLOAT_EQ(env.observations()(1, 0), 1.0f) << "only itself, at row 2 of 2";
  EXPECT_FLOAT_EQ(env.global_state()[4], 0.5f) << "the global state has the goal";
  EXPECT_THROW(env.set_state({0, 2, 2, 2, 1, 0, 0, 0}), std::invalid_argument) << "a wall";
}

TEST(CoopGoal_Unit, RegisteredWithItsKeywordsAndTheContract) {
  auto env = make_multi_agent("CoopGoal-v0", {{"reward", "individual"}, {"size", "4"}});
  EXPECT_EQ(env->episode_limit(), 50);
  EXPECT_EQ(env->num_agents(), 2);
  EXPECT_EQ(env->agent_name(1), "agent_1");
  EXPECT_THROW(make_multi_agent("CoopGoal-v0", {{"reward", "shared"}}), std::invalid_argument);
  EXPECT_THROW(make_multi_agent("CoopGoal-v0", {{"size", "2"}, {"agents", "4"}}),
               std::invalid_argument);
  EXPECT_THROW(make_multi_agent("CoopGoal-v0", {{"map", "..x/..."}}), std::invalid_argument);
  EXPECT_THROW(make_multi_agent("CoopGoal-v0", {{"map", "#./.#"}, {"agents", "2"}}),
               std::invalid_argument);
  const auto results = check_multi_agent_env([] { return make_multi_agent("CoopGoal-v0"); }, 2);
  for (const auto& r : results) EXPECT_EQ(r.status, CheckResult::Status::kPass) << r.name;
}

}  // namespace
}  // namespace rl
