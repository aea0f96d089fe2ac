#include "rl/greedy_checks.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "envs/classic_control/cart_pole.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

// "Push towards the side the pole leans to" keeps CartPole up for a while; it is
// a deterministic policy whose episodes we can replay one by one.
int lean_policy(const float* obs) { return obs[2] + obs[3] > 0 ? 1 : 0; }

TEST(EvaluateBatched_Unit, EachEnvPlaysOneWholeEpisodeFromItsSeed) {
  for (const AutoReset mode : {AutoReset::kNextStep, AutoReset::kSameStep}) {
    auto vec = make_vector_env<int>("CartPole-v1", {}, 3, mode);
    const auto batched =
        evaluate_batched<int>(vec, 40, [](const VectorEnv<int>::Observations& obs) {
          std::vector<int> actions;
          for (Eigen::Index i = 0; i < obs.rows(); ++i) actions.push_back(lean_policy(&obs(i, 0)));
          return actions;
        });
    auto single = make_env<Eigen::VectorXf, int>("CartPole-v1", {});
    const auto one_by_one = evaluate<Eigen::VectorXf, int>(
        *single, 3, 40, [](const Eigen::VectorXf& obs) { return lean_policy(obs.data()); });
    EXPECT_EQ(batched.returns, one_by_one.returns);
    EXPECT_EQ(batched.lengths, one_by_one.lengths);
  }
}

Evaluation returns_of(std::vector<double> returns) {
  Evaluation e;
  e.returns = std::move(returns);
  e.lengths.assign(e.returns.size(), 1);
  return e;
}

TEST(GreedyChecks_Unit, DueOnlyAfterAGoodTrainingEpisodeAndAGap) {
  GreedyChecks checks({/*episodes=*/5, /*solved_return=*/475, /*min_gap=*/1000});
  EXPECT_FALSE(checks.due(474, 100));
  EXPECT_TRUE(checks.due(475, 100));
  checks.record(returns_of({300, 400}), 100);
  EXPECT_FALSE(checks.due(500, 1099)) << "within min_gap of the last check";
  EXPECT_TRUE(checks.due(500, 1100));
  EXPECT_FALSE(GreedyChecks({0, 475, 0}).due(500, 100)) << "episodes = 0 turns checks off";
}

TEST(GreedyChecks_Unit, ATriggerMarginStartsChecksBelowTheBarButPassesOnlyAtIt) {
  GreedyCheckConfig config{5, 475, 0};
  config.trigger_margin = 275;
  GreedyChecks checks(config);
  EXPECT_FALSE(checks.due(199, 100));
  EXPECT_TRUE(checks.due(200, 100));
  checks.record(returns_of({470, 500}), 100);
  EXPECT_FALSE(checks.solved()) << "the pass criterion is still 475";
  config.trigger_margin = -1;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(GreedyChecks_Unit, KeepsTheBestAndPassesOnlyWhenEveryEpisodeReachesTheBar) {
  GreedyChecks checks({3, 475, 0});
  EXPECT_TRUE(checks.record(returns_of({400, 450, 500}), 10));
  EXPECT_FALSE(checks.record(returns_of({100, 100, 100}), 20)) << "worse than the best";
  EXPECT_TRUE(checks.record(returns_of({500, 500, 470}), 30)) << "mean 490 beats 450";
  EXPECT_FALSE(checks.solved()) << "one episode below 475";
  EXPECT_EQ(checks.best_step(), 30);
  EXPECT_TRUE(checks.record(returns_of({480, 490, 500}), 40)) << "ties and better go to the later";
  EXPECT_TRUE(checks.solved());
  EXPECT_EQ(checks.solved_step(), 40);
  EXPECT_FALSE(checks.due(500, 1000)) << "no checks after a pass";
  EXPECT_NE(checks.next_seed(7), GreedyChecks({3, 475, 0}).next_seed(7))
      << "each check plays new episodes";

  GreedyChecks restored({3, 475, 0});
  restored.load_json(checks.to_json());
  EXPECT_EQ(restored.to_json(), checks.to_json());
  EXPECT_THROW(checks.record(returns_of({}), 50), std::invalid_argument);
}

TEST(GreedyChecks_Unit, MeanCriterionPassesOnTheAverage) {
  GreedyCheckConfig config{3, 200, 0};
  config.criterion = "mean";
  GreedyChecks checks(config);
  checks.record(returns_of({150, 250, 260}), 10);
  EXPECT_TRUE(checks.solved()) << "mean 220 reaches 200 though one episode does not";
  config.criterion = "median";
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(GreedyChecks_Unit, RankByGoalPrefersMoreEpisodesAtTheGoalOverReturn) {
  GreedyCheckConfig config;
  config.episodes = 2;
  config.rank = "goal";
  GreedyChecks checks(config);
  auto check = [](std::vector<double> returns, std::vector<std::uint8_t> terminated) {
    Evaluation e = returns_of(std::move(returns));
    e.terminated = std::move(terminated);
    return e;
  };
  EXPECT_TRUE(checks.record(check({-150, -200}, {1, 0}), 100));
  EXPECT_FALSE(checks.record(check({-120, -200}, {0, 0}), 200)) << "a better return, no goal";
  EXPECT_TRUE(checks.record(check({-190, -195}, {1, 1}), 300)) << "both at the goal wins";
  EXPECT_TRUE(checks.record(check({-180, -185}, {1, 1}), 400)) << "as many goals, better return";
  EXPECT_DOUBLE_EQ(checks.best_mean(), -182.5);
  EXPECT_EQ(checks.to_json()["best_goal_share"], 1.0);

  GreedyCheckConfig by_return = config;
  by_return.rank = "return";
  GreedyChecks plain(by_return);
  plain.record(check({-150, -200}, {1, 0}), 100);
  EXPECT_TRUE(plain.record(check({-120, -200}, {0, 0}), 200));
}

TEST(GreedyChecks_Unit, EveryReplacesTheTriggerAndSolvedNeedNotStop) {
  GreedyCheckConfig config;
  config.episodes = 1;
  config.every = 50;
  config.solved_return = 10;
  config.stop_when_solved = false;
  GreedyChecks checks(config);
  EXPECT_FALSE(checks.due(1e9, 1000)) << "the run schedules checks itself with every";
  checks.record(returns_of({20}), 50, 1.5);
  EXPECT_TRUE(checks.solved());
  EXPECT_FALSE(checks.stops_training());
  checks.record(returns_of({30}), 100, 3.0);
  EXPECT_EQ(checks.solved_step(), 50) << "the first pass, not the latest";
  EXPECT_DOUBLE_EQ(checks.solved_seconds(), 1.5);
  config.stop_when_solved = true;
  GreedyChecks stopping(config);
  stopping.record(returns_of({20}), 50);
  EXPECT_TRUE(stopping.stops_training());
  config.rank = "best";
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rl
