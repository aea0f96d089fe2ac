// Tabular independent Q-learning: its update on hand-computed numbers, one
// table per agent or a shared one, tables saved and loaded, and learning the
// workshop's cooperative task with the team reward, and a NaN update stopping
// the run.
#include "agents/multi_agent/independent_q_learning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "agents/training/iql_trainee.hpp"
#include "envs/registry.hpp"
#include "rl/training_run.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/summary_warnings.hpp"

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

/// Independent Q-learning whose update turns NaN from its 300th env step on, as
/// a NaN reward of a user's env would make it (through the learn() hook).
class PoisonedIql : public IndependentQLearning {
 public:
  using IndependentQLearning::IndependentQLearning;
  std::int64_t poisoned_from = 300;

  double learn(int agent, const AgentTransition& transition) override {
    const double error = IndependentQLearning::learn(agent, transition);
    return env_steps() >= poisoned_from ? std::nan("") : error;
  }
};

TEST(IqlTrainee_Unit, ANanTdErrorStopsTheRunAtItsEpisodeNotAtTheNextRow) {
  IqlConfig config;
  config.episodes = 2000;
  const auto make_env = [] { return make_multi_agent("CoopGoal-v0", {{"size", "4"}}); };
  PoisonedIql agent(2, 4, make_env()->observation_space().size(), config, 3);
  IqlTrainee trainee(agent, make_env);
  RunSetup setup;
  setup.app = "independent_q_learning_test";
  setup.title = "CoopGoal-v0";
  setup.run_dir = testing::scratch_path("independent_q_learning_test", "nan");
  std::filesystem::create_directories(setup.run_dir);
  setup.seed = 3;
  setup.quiet = true;
  TrainingRunConfig run;
  run.eval_episodes = 10;
  run.log_every = 1000;  // episodes: far more than the poisoned step takes
  const auto summary = TrainingRun(setup, run).train(trainee);
  const std::string message = testing::warning_message(summary, "non_finite");
  EXPECT_NE(message.find("max_td_error became nan"), std::string::npos)
      << summary["warnings"].dump(2);
  const auto steps = summary["env_steps"].get<std::int64_t>();
  EXPECT_GT(steps, agent.poisoned_from);
  EXPECT_LE(steps, agent.poisoned_from + 50) << "CoopGoal's episodes end within 50 steps";
  EXPECT_LT(summary["episodes"].get<int>(), 1000) << "stopped before the first row";
  EXPECT_TRUE(std::isfinite(summary["eval_mean_return"].get<double>()));
}

}  // namespace
}  // namespace rl
