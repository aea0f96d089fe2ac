// CartPole against Gymnasium's rules (gymnasium/envs/classic_control/cartpole.py).
#include "envs/classic_control/cart_pole.hpp"

#include <gtest/gtest.h>

#include "envs/registry.hpp"

namespace rl {
namespace {

TEST(CartPole_Reference, OneStepMatchesGymnasiumsEquations) {
  // Evaluated by hand from Gymnasium's equations for state (0.01, 0.02, 0.03, 0.04)
  // and a push to the right: xacc = 9.73396, thetaacc = -14.15343.
  CartPole env;
  env.reset(0);
  env.set_state({0.01, 0.02, 0.03, 0.04});
  const auto step = env.step(1);
  EXPECT_NEAR(step.observation[0], 0.0104, 1e-6);
  EXPECT_NEAR(step.observation[1], 0.2146792, 1e-6);
  EXPECT_NEAR(step.observation[2], 0.0308, 1e-6);
  EXPECT_NEAR(step.observation[3], -0.2430687, 1e-6);
  EXPECT_EQ(step.reward, 1.0);
  EXPECT_FALSE(step.done());
}

TEST(CartPole_Reference, SemiImplicitIntegratorUpdatesVelocitiesFirst) {
  CartPoleParams params;
  params.semi_implicit = true;
  CartPole env(params);
  env.reset(0);
  env.set_state({0.01, 0.02, 0.03, 0.04});
  const auto step = env.step(1);
  EXPECT_NEAR(step.observation[1], 0.2146792, 1e-6);
  EXPECT_NEAR(step.observation[0], 0.01 + 0.02 * 0.2146792, 1e-6);
  EXPECT_NEAR(step.observation[2], 0.03 + 0.02 * -0.2430687, 1e-6);
}

TEST(CartPole_Reference, TerminatesPastTheAngleAndPositionLimitsWithReward1) {
  CartPole env;
  const double edge = CartPole::kThetaThreshold;
  for (const std::vector<double>& state : {std::vector<double>{0, 0, edge + 1e-3, 0.5},
                                           {0, 0, -edge - 1e-3, -0.5},
                                           {2.4, 1.0, 0, 0},
                                           {-2.4, -1.0, 0, 0}}) {
    env.reset(0);
    env.set_state(state);
    const auto step = env.step(0);
    EXPECT_TRUE(step.terminated) << state[0] << " " << state[2];
    EXPECT_FALSE(step.truncated);
    EXPECT_EQ(step.reward, 1.0) << "the terminating step still pays 1";
  }
  env.reset(0);
  env.set_state({2.3, 0, edge - 0.01, 0});
  EXPECT_FALSE(env.step(0).terminated);
  EXPECT_NEAR(CartPole::kThetaThreshold, 0.2094395102, 1e-9);
}

TEST(CartPole_Reference, SuttonBartoReward) {
  auto env = make_env<Eigen::VectorXf, int>("CartPole-v1", {{"sutton_barto_reward", "true"}});
  env->reset(0);
  EXPECT_EQ(env->step(0).reward, 0.0);
  env->set_state({3.0, 0, 0, 0});
  EXPECT_EQ(env->step(0).reward, -1.0);
}

TEST(CartPole_Reference, ResetIsUniformInTheSmallBoxAndSeeded) {
  CartPole env;
  double largest = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto first = env.reset(seed);
    largest = std::max(largest, double(first.cwiseAbs().maxCoeff()));
  }
  EXPECT_LE(largest, 0.05);
  EXPECT_GT(largest, 0.04);
  EXPECT_EQ(env.reset(7), env.reset(7));
  EXPECT_NE(env.reset(7), env.reset(8));
}

TEST(CartPole_Reference, RegisteredLimitsTruncate) {
  for (auto [id, limit] : {std::pair{"CartPole-v1", 500}, std::pair{"CartPole-v0", 200}}) {
    auto env = make_env<Eigen::VectorXf, int>(id);
    EXPECT_EQ(env->max_episode_steps(), limit);
    env->reset(0);
    StepResult<Eigen::VectorXf> step;
    int steps = 0;
    do {
      env->set_state({0, 0, 0, 0});  // hold the pole upright
      step = env->step(steps % 2);
      ++steps;
    } while (!step.done());
    EXPECT_EQ(steps, limit) << id;
    EXPECT_TRUE(step.truncated);
    EXPECT_FALSE(step.terminated);
  }
}

TEST(CartPole_Unit, BadInput) {
  CartPole env;
  EXPECT_THROW(env.step(0), ResetNeeded);
  env.reset(0);
  EXPECT_THROW(env.step(2), std::invalid_argument);
  EXPECT_THROW(env.set_state({0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(make("CartPole-v1", {{"kinematics_integrator", "rk4"}}), std::invalid_argument);
}

}  // namespace
}  // namespace rl
