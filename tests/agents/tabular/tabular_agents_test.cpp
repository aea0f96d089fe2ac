// Learning tests for the tabular agents, with fixed seeds, kept to well under a
// second each: every agent solves the deterministic lake, Q-learning's tuned
// settings match value iteration on the slippery one, and the workshop's own
// settings fail exactly as the workshop's Python does.
#include <gtest/gtest.h>

#include "agents/tabular/planning.hpp"
#include "agents/tabular/q_learning.hpp"
#include "agents/tabular/tabular_evaluation.hpp"
#include "agents/tabular/tabular_factory.hpp"
#include "envs/registry.hpp"
#include "envs/toy_text/frozen_lake.hpp"

namespace rl {
namespace {

bool at_goal(int state) { return state == 15; }

double train_and_evaluate(TabularAgent& agent, DiscreteEnv& env, int episodes, std::uint64_t seed) {
  for (int episode = 0; episode < episodes; ++episode) {
    agent.train_episode(env, episode == 0 ? std::optional(seed) : std::nullopt);
  }
  return evaluate_greedy(agent, env, 1000, seed + 1, at_goal).success_rate();
}

TabularConfig tuned_deterministic() {
  TabularConfig config;
  config.epsilon = Schedule::exponential(1.0, 0.01, 0.99, "episode");
  config.tie_break = "random";
  return config;
}

class EveryAgent_Learning : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAgent_Learning, SolvesTheDeterministicLake) {
  auto env = make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}});
  auto agent = make_tabular_agent(GetParam(), 16, 4, tuned_deterministic(), /*seed=*/3);
  EXPECT_EQ(train_and_evaluate(*agent, *env, 1000, 3), 1.0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Tabular, EveryAgent_Learning, ::testing::ValuesIn(tabular_algorithms()));

TEST(QLearning_Reference, WorkshopSettingsNeverReachTheGoal) {
  // The workshop: epsilon x0.995 per step reaches its floor after 919 steps, before
  // any reward, and numpy's argmax of an all-zero row always picks Left.
  TabularConfig workshop;
  workshop.tie_break = "first";
  auto env = make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}});
  QLearning agent(16, 4, workshop, /*seed=*/0);
  EXPECT_EQ(train_and_evaluate(agent, *env, 2000, 0), 0.0);
  EXPECT_TRUE((agent.q_table().array() == 0.0).all()) << "no reward was ever seen";
  EXPECT_DOUBLE_EQ(agent.epsilon(), 0.01);
}

TEST(QLearning_Learning, RandomTieBreakingAloneFixesTheWorkshopSettings) {
  TabularConfig workshop;
  workshop.tie_break = "random";
  auto env = make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}});
  QLearning agent(16, 4, workshop, /*seed=*/0);
  EXPECT_EQ(train_and_evaluate(agent, *env, 2000, 0), 1.0);
}

TEST(QLearning_Learning, TunedSlipperyPolicyMatchesValueIteration) {
  // The shipped slippery_4x4 settings, on a shorter budget, over five seeds. A
  // single run's greedy policy can be trapped: with gamma near 1 the top row's
  // actions end nearly tied, and "up" everywhere there never leaves it (the app's
  // greedy checks keep the best table against this). Four seeds of five must
  // reach the reference.
  TabularConfig config;
  const int episodes = 30000;
  config.gamma = 0.999;
  config.alpha = Schedule::linear(0.1, 0.001, episodes, "episode");
  config.epsilon = Schedule::linear(1.0, 0.1, episodes / 2, "episode");
  int reached = 0;
  double reference = 0;
  std::vector<double> learned;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    auto env = make_env<int, int>("FrozenLake-v1");
    QLearning agent(16, 4, config, seed);
    for (int episode = 0; episode < episodes; ++episode) {
      agent.train_episode(*env, episode == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt);
    }
    const TabularModel& model = *env->model();
    reference = best_stationary_policy(model, 100).horizon_return;
    learned.push_back(horizon_return(model, greedy_policy(agent.q_table(), true), 100));
    reached += learned.back() > reference - 0.02;
  }
  EXPECT_GE(reached, 4) << "reference " << reference << ", learned "
                        << ::testing::PrintToString(learned);
}

TEST(TabularAgent_Unit, TruncationBootstrapsTerminationDoesNot) {
  TabularConfig config;
  config.alpha = Schedule::constant(1.0);
  config.gamma = 0.5;
  QLearning agent(2, 1, config, 0);
  Eigen::MatrixXd q(2, 1);
  q << 0.0, 4.0;
  agent.set_q_table(q);
  agent.learn({0, 0, 1.0, 1, /*terminated=*/false}, 0);
  EXPECT_DOUBLE_EQ(agent.q_table()(0, 0), 1.0 + 0.5 * 4.0);
  agent.learn({0, 0, 1.0, 1, /*terminated=*/true}, -1);
  EXPECT_DOUBLE_EQ(agent.q_table()(0, 0), 1.0);
}

TEST(TabularAgent_Unit, TargetsOfSarsaAndExpectedSarsa) {
  TabularConfig config;
  config.alpha = Schedule::constant(1.0);
  config.gamma = 1.0;
  config.epsilon = Schedule::constant(0.5);
  Eigen::MatrixXd q(2, 2);
  q << 0, 0, 2, 6;
  auto sarsa = make_tabular_agent("sarsa", 2, 2, config, 0);
  sarsa->set_q_table(q);
  sarsa->learn({0, 0, 0.0, 1, false}, /*next_action=*/0);
  EXPECT_DOUBLE_EQ(sarsa->q_table()(0, 0), 2.0) << "SARSA uses the next action taken";
  auto expected = make_tabular_agent("expected_sarsa", 2, 2, config, 0);
  expected->set_q_table(q);
  expected->learn({0, 0, 0.0, 1, false}, 0);
  // epsilon/2 on each action, the rest on the greedy one: 0.25*2 + 0.75*6
  EXPECT_DOUBLE_EQ(expected->q_table()(0, 0), 5.0);
}

// A user's subclass: Boltzmann (softmax) exploration replaces epsilon-greedy by
// overriding one hook, without copying the agent.
class BoltzmannQLearning : public QLearning {
 public:
  BoltzmannQLearning(int states, int actions, TabularConfig config, std::uint64_t seed,
                     double temperature)
      : QLearning(states, actions, std::move(config), seed), temperature_(temperature) {}
  int explore(int state) override {
    const auto row = q_table().row(state);
    const Eigen::ArrayXd weights = ((row.array() - row.maxCoeff()) / temperature_).exp();
    double u = uniform01(rng_) * weights.sum();
    for (int a = 0; a < weights.size(); ++a) {
      if ((u -= weights[a]) < 0) return a;
    }
    return static_cast<int>(weights.size()) - 1;
  }

 private:
  double temperature_;
};

TEST(TabularAgent_Learning, SubclassOverridesExploration) {
  auto env = make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}});
  BoltzmannQLearning agent(16, 4, tuned_deterministic(), 5, /*temperature=*/0.05);
  EXPECT_EQ(train_and_evaluate(agent, *env, 1500, 5), 1.0);
}

TEST(TabularAgent_Unit, ConfigValidationNamesTheField) {
  TabularConfig config;
  config.gamma = 1.5;
  EXPECT_THROW(QLearning(16, 4, config, 0), std::invalid_argument);
  config = {};
  config.alpha = Schedule::constant(0.0);
  EXPECT_THROW(QLearning(16, 4, config, 0), std::invalid_argument);
  config = {};
  config.tie_break = "last";
  EXPECT_THROW(QLearning(16, 4, config, 0), std::invalid_argument);
  EXPECT_THROW(make_tabular_agent("monte_carlo", 16, 4, {}, 0), std::invalid_argument);
  QLearning agent(16, 4, {}, 0);
  EXPECT_THROW(agent.set_q_table(Eigen::MatrixXd::Zero(8, 4)), std::invalid_argument);
}

}  // namespace
}  // namespace rl
