#include "agents/tabular/planning.hpp"

#include <gtest/gtest.h>

#include "envs/registry.hpp"

namespace rl {
namespace {

// A chain of two states: in state 0, action 1 reaches the goal (reward 1) with
// probability 0.5 and otherwise stays; action 0 stays. Hand-computed:
// within H steps, always choosing 1 succeeds with probability 1 - 0.5^H.
TabularModel coin_chain() {
  TabularModel model;
  model.num_states = 2;
  model.num_actions = 2;
  model.initial_distribution = {1.0, 0.0};
  model.transitions = {
      {{{1.0, 0, 0.0, false}}, {{0.5, 1, 1.0, true}, {0.5, 0, 0.0, false}}},
      {{{1.0, 1, 0.0, true}}, {{1.0, 1, 0.0, true}}},
  };
  return model;
}

TEST(Planning_Unit, HandComputedChain) {
  const auto model = coin_chain();
  EXPECT_NEAR(finite_horizon_optimum(model, 3), 1 - 0.125, 1e-12);
  EXPECT_NEAR(horizon_return(model, one_hot_policy({1, 0}, 2), 3), 0.875, 1e-12);
  EXPECT_NEAR(horizon_return(model, one_hot_policy({0, 0}, 2), 3), 0.0, 1e-12);
  Eigen::MatrixXd half(2, 2);
  half << 0.5, 0.5, 0.5, 0.5;
  // Each step succeeds with probability 0.25: 1 - 0.75^2 within two steps.
  EXPECT_NEAR(horizon_return(model, half, 2), 1 - 0.75 * 0.75, 1e-12);
  const auto vi = value_iteration(model, {/*gamma=*/0.9});
  EXPECT_TRUE(vi.converged);
  EXPECT_EQ(vi.policy[0], 1);
  // V = 0.5 + 0.5 * 0.9 V  =>  V = 0.5 / 0.55
  EXPECT_NEAR(vi.values[0], 0.5 / 0.55, 1e-9);
}

TEST(Planning_Unit, DeterministicLakeIsSolvedByTheShortestPath) {
  auto env = make("FrozenLake-v1", {{"is_slippery", "false"}});
  const auto vi = value_iteration(*env->model(), {/*gamma=*/1.0});
  // With gamma = 1 every path to G ties; the tie rule must still walk to G, and
  // the deterministic 4x4 map needs 6 steps.
  EXPECT_NEAR(horizon_return(*env->model(), one_hot_policy(vi.policy, 4), 6), 1.0, 1e-12);
  EXPECT_NEAR(horizon_return(*env->model(), one_hot_policy(vi.policy, 4), 5), 0.0, 1e-12);
}

TEST(Planning_Reference, SlipperyReferencesMatchGymnasiumsComments) {
  // Gymnasium's comments put the optimum at about 0.74 (4x4, 100 steps) and 0.91
  // (8x8, 200 steps).
  auto small = make("FrozenLake-v1");
  EXPECT_NEAR(finite_horizon_optimum(*small->model(), 100), 0.74, 0.01);
  auto big = make("FrozenLake8x8-v1");
  EXPECT_NEAR(finite_horizon_optimum(*big->model(), 200), 0.91, 0.01);
  // A stationary policy can do no better than the time-dependent optimum.
  const auto stationary = best_stationary_policy(*big->model(), 200);
  EXPECT_LE(stationary.horizon_return, finite_horizon_optimum(*big->model(), 200) + 1e-12);
  const auto gamma1 = value_iteration(*big->model(), {/*gamma=*/1.0});
  EXPECT_GE(stationary.horizon_return,
            horizon_return(*big->model(), one_hot_policy(gamma1.policy, 4), 200));
}

TEST(Planning_Unit, GreedyPolicySplitsExactTies) {
  Eigen::MatrixXd q(2, 3);
  q << 1, 1, 0, 0, 2, 1;
  const auto random_ties = greedy_policy(q, true);
  EXPECT_DOUBLE_EQ(random_ties(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(random_ties(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(random_ties(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(greedy_policy(q, false)(0, 0), 1.0);
}

}  // namespace
}  // namespace rl
