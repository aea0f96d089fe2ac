// MountainCar-v0 and MountainCarContinuous-v0 against Gymnasium's rules
// (gymnasium/envs/classic_control/mountain_car.py, continuous_mountain_car.py),
// and the workshop's WindyMountainCar-v0.
#include "envs/classic_control/mountain_car.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "envs/classic_control/windy_mountain_car.hpp"
#include "envs/registry.hpp"
#include "rl/stats.hpp"

namespace rl {
namespace {

TEST(MountainCar_Reference, OneStepMatchesGymnasiumsEquations) {
  // From (-0.5, 0), push right: v = 0.001 - 0.0025 cos(-1.5), then x += v.
  MountainCar env;
  env.reset(0);
  env.set_state({-0.5, 0.0});
  const auto step = env.step(2);
  EXPECT_NEAR(step.observation[1], 0.000823157, 1e-8);
  EXPECT_NEAR(step.observation[0], -0.499176843, 1e-7);
  EXPECT_EQ(step.reward, -1.0);
  EXPECT_FALSE(step.done());
}

TEST(MountainCar_Reference, ResetFromASeedIsGymnasiumsFirstObservation) {
  // Gymnasium 1.2: np_random.uniform(low=-0.6, high=-0.4) from numpy's
  // default_rng(seed), then float32; values from numpy 1.24 (Debian 12).
  struct Case {
    std::uint64_t seed;
    double position;
  };
  for (const auto& [seed, position] : std::vector<Case>{{0, -0.4726076625357092},
                                                        {1, -0.49763567505994866},
                                                        {12345, -0.5545327955065661},
                                                        {4294967296, -0.42205224174437317}}) {
    MountainCar env;
    const auto first = env.reset(seed);
    EXPECT_EQ(env.state()[0], position) << seed;
    EXPECT_EQ(first[0], static_cast<float>(position)) << seed;
    EXPECT_EQ(first[1], 0.0f);
    MountainCarContinuous continuous;
    EXPECT_EQ(continuous.reset(seed)[0], static_cast<float>(position)) << seed;
  }
  // A reset without a seed continues the stream: default_rng(0)'s second draw.
  MountainCar env;
  env.reset(0);
  env.reset();
  EXPECT_EQ(env.state()[0], -0.5460426572472259);
}

TEST(MountainCar_Reference, LeftWallStopsTheCar) {
  MountainCar env;
  env.reset(0);
  env.set_state({-1.19, -0.05});
  const auto step = env.step(0);
  EXPECT_FLOAT_EQ(step.observation[0], -1.2f);
  EXPECT_EQ(step.observation[1], 0.0f) << "a leftward velocity at the wall becomes 0";
  EXPECT_EQ(env.state()[1], 0.0);
}

TEST(MountainCar_Reference, VelocityAndPositionStayInBounds) {
  MountainCar env;
  env.reset(0);
  env.set_state({-0.52, 0.0699});
  const auto fast = env.step(2);
  EXPECT_EQ(env.state()[1], mountain_car::kMaxSpeed) << "clipped to 0.07";
  EXPECT_FALSE(fast.done());
  env.set_state({0.2, -0.0699});
  env.step(0);
  EXPECT_EQ(env.state()[1], -mountain_car::kMaxSpeed);
  env.set_state({0.58, 0.07});
  const auto over = env.step(2);
  EXPECT_EQ(env.state()[0], mountain_car::kMaxPosition) << "clipped to 0.6";
  EXPECT_TRUE(over.terminated);
}

TEST(MountainCar_Reference, TerminatesAtTheGoalWithEnoughVelocity) {
  MountainCar env;
  env.reset(0);
  env.set_state({0.49, 0.02});
  EXPECT_TRUE(env.step(1).terminated) << "0.49 + ~0.02 >= 0.5";
  MountainCar picky(0.05);  // goal_velocity
  picky.reset(0);
  picky.set_state({0.49, 0.02});
  EXPECT_FALSE(picky.step(1).terminated) << "velocity ~0.02 < goal_velocity 0.05";
}

TEST(MountainCar_Reference, StartsUniformlyInTheValleyAtRest) {
  MountainCar env;
  double low = 1, high = -1;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const auto obs = env.reset(seed);
    EXPECT_EQ(obs[1], 0.0f);
    low = std::min(low, double(obs[0]));
    high = std::max(high, double(obs[0]));
  }
  EXPECT_GE(low, -0.6);
  EXPECT_LE(high, -0.4);
  EXPECT_LT(low, -0.59);
  EXPECT_GT(high, -0.41);
  EXPECT_EQ(env.reset(7), env.reset(7)) << "same seed, same start";
}

TEST(MountainCar_Reference, RegisteredLimitsAndTheHeuristic) {
  // The limit truncates an idle car after exactly 200 steps; pushing in the
  // direction of motion reaches the goal well within them from every start.
  auto idle = make_env<Eigen::VectorXf, int>("MountainCar-v0");
  idle->reset(0);
  int steps = 0;
  StepResult<Eigen::VectorXf> step;
  do {
    step = idle->step(1);
    ++steps;
  } while (!step.done());
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(step.truncated);
  EXPECT_FALSE(step.terminated);

  auto env = make_env<Eigen::VectorXf, int>("MountainCar-v0");
  std::vector<double> returns;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    auto obs = env->reset(seed);
    double total = 0;
    for (bool done = false; !done;) {
      auto result = env->step(mountain_car_heuristic(obs));
      total += result.reward, obs = result.observation, done = result.done();
      if (done) {
        EXPECT_TRUE(result.terminated) << "seed " << seed;
      }
    }
    returns.push_back(total);
  }
  const double mean = mean_std(returns).mean;
  EXPECT_GT(mean, -130);
  EXPECT_LT(mean, -90);
}

TEST(MountainCarContinuous_Reference, ThrottleCostAndGoalBonus) {
  auto env = make_env<Eigen::VectorXf, Eigen::VectorXf>("MountainCarContinuous-v0");
  env->reset(0);
  env->set_state({-0.5, 0.0});
  const auto half = env->step(Eigen::VectorXf::Constant(1, 0.5f));
  EXPECT_NEAR(half.observation[1], 0.0015 * 0.5 - 0.0025 * std::cos(-1.5), 1e-8);
  EXPECT_NEAR(half.reward, -0.1 * 0.25, 1e-9);
  env->set_state({0.44, 0.02});  // the goal is 0.45 here
  const auto goal = env->step(Eigen::VectorXf::Constant(1, -1.0f));
  EXPECT_TRUE(goal.terminated);
  EXPECT_NEAR(goal.reward, 100.0 - 0.1, 1e-9);
  EXPECT_THROW(env->step(Eigen::VectorXf::Constant(1, 2.0f)), std::exception)
      << "after the goal the episode has ended";
  EXPECT_EQ(spec("MountainCarContinuous-v0").max_episode_steps, 999);
}

// Without wind, the workshop's car is the plain valley without the wall rule,
// moved twice per step, and its reward the progress (x + 1.2) / 1.8, plus 10
// at the goal.
TEST(WindyMountainCar_Reference, NoWindIsTheWorkshopsDoubleMove) {
  auto env = make_env<Eigen::VectorXf, int>("WindyMountainCar-v0", {{"wind_strength", "0"}});
  auto obs = env->reset(3);
  EXPECT_FLOAT_EQ(obs[0], -0.5f) << "the workshop's fixed start";
  mountain_car::State plain{-0.5, 0.0};
  bool reached = false;
  for (int t = 0; t < 200 && !reached; ++t) {
    const int action = mountain_car_heuristic(obs);
    const auto step = env->step(action);
    plain = mountain_car::advance(plain, mountain_car::kForce * (action - 1), false);
    plain.position = std::clamp(plain.position + plain.velocity, -1.2, 0.6);
    ASSERT_FLOAT_EQ(step.observation[0], static_cast<float>(plain.position)) << t;
    ASSERT_FLOAT_EQ(step.observation[1], static_cast<float>(plain.velocity)) << t;
    reached = plain.position >= 0.5;
    EXPECT_NEAR(step.reward, (plain.position + 1.2) / 1.8 + (reached ? 10 : 0), 1e-9);
    EXPECT_EQ(step.terminated, reached);
    obs = step.observation;
  }
  EXPECT_TRUE(reached);
}

// With the wind as a force of strength 0, a random start and the sparse reward,
// the windy car is MountainCar-v0, step for step.
TEST(WindyMountainCar_Reference, NoForceWindIsMountainCar) {
  auto windy = make_env<Eigen::VectorXf, int>(
      "WindyMountainCar-v0",
      {{"wind", "force"}, {"wind_strength", "0"}, {"random_start", "true"}, {"reward", "sparse"}});
  auto plain = make_env<Eigen::VectorXf, int>("MountainCar-v0");
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    windy->reset(seed);
    const auto start = windy->state();
    plain->reset(seed);
    plain->set_state({start[0], start[1]});
    for (int t = 0; t < 200; ++t) {
      const int action = (t / 17 + static_cast<int>(seed)) % 3;  // includes runs into the wall
      const auto a = windy->step(action);
      const auto b = plain->step(action);
      ASSERT_EQ(a.observation.head(2), b.observation) << "seed " << seed << " step " << t;
      ASSERT_EQ(a.reward, b.reward);
      ASSERT_EQ(a.terminated, b.terminated);
      ASSERT_EQ(a.truncated, b.truncated);
      if (a.done()) break;
    }
  }
}

TEST(WindyMountainCar_Reference, TheWorkshopsWindIsAddedToTheVelocityAndMovesTheCarAgain) {
  WindyMountainCar env;  // wind_strength 0.1, velocity wind
  env.reset(11);
  env.set_state({-0.3, 0.01, 0.0});
  const auto step = env.step(1);
  const double wind = env.state()[2];
  ASSERT_NE(wind, 0.0);
  const auto first = mountain_car::advance({-0.3, 0.01}, 0.0, false);
  const double velocity = std::clamp(first.velocity + wind, -0.07, 0.07);
  const double position = std::clamp(first.position + velocity, -1.2, 0.6);
  EXPECT_FLOAT_EQ(step.observation[1], static_cast<float>(velocity));
  EXPECT_FLOAT_EQ(step.observation[0], static_cast<float>(position));
  EXPECT_NEAR(step.reward, (position + 1.2) / 1.8 - 0.1 * std::abs(wind), 1e-9);
}

TEST(WindyMountainCar_Unit, GustsPersistWithTheirStandardDeviation) {
  WindyMountainCarParams params;
  params.wind = WindyMountainCarParams::Wind::kForce;
  params.wind_strength = 2.0;
  params.gust_persistence = 0.9;
  WindyMountainCar env(params);
  env.reset(5);
  std::vector<double> winds;
  for (int t = 0; t < 20000; ++t) {
    env.set_state({-0.5, 0.0, env.state()[2]});  // keep the car in the valley
    env.step(1);
    winds.push_back(env.state()[2]);
  }
  const auto stats = mean_std(winds);
  EXPECT_NEAR(stats.mean, 0.0, 0.2);
  EXPECT_NEAR(stats.std, 2.0, 0.15);
  double lag1 = 0;
  for (std::size_t t = 1; t < winds.size(); ++t) lag1 += winds[t] * winds[t - 1];
  lag1 /= (winds.size() - 1) * stats.std * stats.std;
  EXPECT_NEAR(lag1, 0.9, 0.03);
}

TEST(WindyMountainCar_Reference, SameSeedSameEpisode) {
  auto run = [](std::uint64_t seed) {
    auto env = make_env<Eigen::VectorXf, int>("WindyMountainCar-v0", {{"wind_strength", "0.05"}});
    std::vector<float> trace;
    auto obs = env->reset(seed);
    for (int t = 0; t < 200; ++t) {
      const auto step = env->step(t % 3);
      trace.push_back(step.observation[0]);
      trace.push_back(static_cast<float>(step.reward));
      if (step.done()) break;
    }
    return trace;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(WindyMountainCar_Unit, SparseRewardObservedWindAndTruncation) {
  auto env = make_env<Eigen::VectorXf, int>("WindyMountainCar-v0", {{"reward", "sparse"},
                                                                    {"observe_wind", "true"},
                                                                    {"wind", "force"},
                                                                    {"wind_strength", "0.5"}});
  EXPECT_EQ(std::get<Box>(env->observation_space()).size(), 3);
  env->reset(0);
  int steps = 0;
  StepResult<Eigen::VectorXf> step;
  do {
    step = env->step(1);  // idle: the wind alone does not lift the car out
    ++steps;
    EXPECT_EQ(step.reward, -1.0);
  } while (!step.done());
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(step.truncated);
}

TEST(WindyMountainCar_Unit, BadKeywordsAreRejectedByName) {
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"wind_strength", "-0.1"},
                                                        {"wind", "breeze"},
                                                        {"gust_persistence", "1"},
                                                        {"reward", "dense"},
                                                        {"observe_wind", "maybe"},
                                                        {"windspeed", "1"}}) {
    try {
      make("WindyMountainCar-v0", {{key, value}});
      ADD_FAILURE() << key << "=" << value << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(key), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace rl
