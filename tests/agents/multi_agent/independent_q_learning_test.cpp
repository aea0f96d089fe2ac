// Tabular independent Q-learning: its update on hand-computed numbers, one
// table per agent or a shared one, tables saved and loaded, and learning the
// workshop's cooperative task with the team reward.
#include "agents/multi_agent/independent_q_learning.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "agents/training/iql_trainee.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

IqlConfig plain_config() {
  IqlConfig config;
  config.tabular.alpha = Schedule::constant(0.5);
  config.tabular.gamma = 0.9;
  return config;
}

TEST(IndependentQLearning_Unit, UpdatesTowardRewardPlusDiscountedBestNextValue) {
  IndependentQLearning agent(2, 3, 2, plain_config(), 0);
  const float o[] = {0.0f, 1.0f}, next[] = {1.0f, 1.0f};
  agent.values(0, next) = {2.0, 4.0, 1.0};
  // Q(o, 1) = 0 + 0.5 * (1 + 0.9 * 4 - 0) = 2.3
  EXPECT_DOUBLE_EQ(agent.learn(0, {o, 1, 1.0, next, false}), 4.6);
  EXPECT_DOUBLE_EQ(agent.values(0, o)[1], 2.3);
  // Terminated: the target is the reward alone: 2.3 + 0.5 * (1 - 2.3) = 1.65.
  agent.learn(0, {o, 1, 1.0, next, true});
  EXPECT_DOUBLE_EQ(agent.values(0, o)[1], 1.65);
  EXPECT_DOUBLE_EQ(agent.values(1, o)[1], 0.0) << "agent 1 has its own table";
  IqlConfig shared = plain_config();
  shared.share_table = true;
  IndependentQLearning sharing(2, 3, 2, shared, 0);
  sharing.learn(0, {o, 1, 1.0, next, true});
  EXPECT_DOUBLE_EQ(sharing.values(1, o)[1], 0.5) << "one table for both";
}

TEST(IndependentQLearning_Unit, TablesSaveAndLoadExactly) {
  IndependentQLearning agent(2, 3, 2, plain_config(), 0);
  const float o[] = {0.25f, 1.0f}, next[] = {1.0f / 3, 1.0f};
  agent.learn(0, {o, 2, 0.1, next, false});
  agent.learn(1, {next, 0, -0.7, o, false});
  std::stringstream saved;
  agent.save_tables(saved);
  IndependentQLearning copy(2, 3, 2, plain_config(), 1);
  copy.load_tables(saved);
  EXPECT_EQ(copy.values(0, o), agent.values(0, o));
  EXPECT_EQ(copy.values(1, next), agent.values(1, next));
  EXPECT_EQ(copy.states_seen(0), agent.states_seen(0));
  IndependentQLearning other(2, 4, 2, plain_config(), 1);
  std::stringstream again(saved.str());
  EXPECT_THROW(other.load_tables(again), std::runtime_error) << "4 actions, not 3";
  std::stringstream junk("not tables");
  EXPECT_THROW(copy.load_tables(junk), std::runtime_error);
}

TEST(IndependentQLearning_Learning, TeamRewardTeachesTheAgentsToMeetOnTheGoal) {
  IqlConfig config;
  config.episodes = 6000;
  auto probe = make_multi_agent("CoopGoal-v0", {{"size", "4"}});
  IndependentQLearning agent(2, 4, probe->observation_space().size(), config, 3);
  IqlTrainee trainee(agent, [] { return make_multi_agent("CoopGoal-v0", {{"size", "4"}}); });
  trainee.begin(3);
  for (int e = 0; e < config.episodes; ++e) trainee.advance();
  const auto evaluation = trainee.greedy_check(200, 1000);
  double together = 0;
  for (auto t : evaluation.terminated) together += t;
  EXPECT_GE(together / 200, 0.95);
}

}  // namespace
}  // namespace rl
