// LunarLander-v3 against Gymnasium's rules (gymnasium/envs/box2d/lunar_lander.py),
// and end to end through Gymnasium's own heuristic pilot.
#include "envs/box2d/lunar_lander.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <sstream>

#include "envs/registry.hpp"

namespace rl {
namespace {

double shaping(const Eigen::VectorXf& s) {
  return -100 * std::hypot(s[0], s[1]) - 100 * std::hypot(s[2], s[3]) - 100 * std::abs(s[4]) +
         10 * s[6] + 10 * s[7];
}

template <class Policy>
double play(AnyEnv& env, std::uint64_t seed, Policy policy, int* steps = nullptr) {
  Eigen::VectorXf obs = env.reset_flat(seed);
  double total = 0.0;
  for (int t = 0;; ++t) {
    const auto step = env.step_flat(policy(obs));
    total += step.reward;
    obs = step.observation;
    if (step.done()) {
      if (steps) *steps = t + 1;
      return total;
    }
  }
}

TEST(LunarLander_Reference, SameSeedSameTerrainAndTrajectory) {
  LunarLander a, b;
  a.reset(11);
  b.reset(11);
  EXPECT_EQ(a.world().terrain(), b.world().terrain());
  for (int t = 0; t < 200; ++t) {
    const int action = t % 4;
    const auto sa = a.step(action);
    const auto sb = b.step(action);
    ASSERT_EQ(sa.observation, sb.observation) << "step " << t;
    ASSERT_EQ(sa.reward, sb.reward);
    if (sa.done()) break;
  }
  b.reset(12);
  EXPECT_NE(a.world().terrain(), b.world().terrain());
}

TEST(LunarLander_Reference, TerrainFlattensThePadAndSmoothsTheRest) {
  LunarLander env;
  const double world_height = 400.0 / 30.0, pad = world_height / 4;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed);
    const auto& terrain = env.world().terrain();
    ASSERT_EQ(terrain.size(), 11u);
    // Chunks 4-6 average three pad heights with Gymnasium's 0.33: 0.99 of the pad.
    for (int i = 4; i <= 6; ++i) EXPECT_NEAR(terrain[i], 0.99 * pad, 1e-12);
    for (double h : terrain) {
      EXPECT_GE(h, 0.0);
      EXPECT_LE(h, 0.99 * world_height / 2);
    }
  }
}

TEST(LunarLander_Reference, ResetTakesOneNoOpStepFromTheTopCentre) {
  LunarLander env;
  const auto obs = env.reset(3);
  EXPECT_NEAR(obs[0], 0.0, 0.01) << "starts at the centre, pushed for one frame";
  EXPECT_GT(obs[1], 1.3);
  EXPECT_NE(obs[2], 0.0f) << "the random push has acted";
  EXPECT_EQ(obs[6], 0.0f);
  EXPECT_EQ(obs[7], 0.0f);
}

TEST(LunarLander_Reference, RewardIsTheChangeOfShapingMinusFuel) {
  LunarLander env;
  auto obs = env.reset(5);
  const double fuel[4] = {0.0, 0.03, 0.30, 0.03};
  for (int t = 0; t < 40; ++t) {
    const int action = (t / 3) % 4;
    const auto step = env.step(action);
    ASSERT_FALSE(step.done());
    // The observations are float32 roundings of what the env computed with.
    EXPECT_NEAR(step.reward, shaping(step.observation) - shaping(obs) - fuel[action], 1e-3)
        << "step " << t << ", action " << action;
    obs = step.observation;
  }
}

TEST(LunarLander_Reference, MainEngineLiftsAndSideEnginesTurn) {
  LunarLander idle, main, left, right;
  for (LunarLander* env : {&idle, &main, &left, &right}) env->reset(8);
  Eigen::VectorXf o_idle, o_main, o_left, o_right;
  for (int t = 0; t < 10; ++t) {
    o_idle = idle.step(0).observation;
    o_main = main.step(2).observation;
    o_left = left.step(1).observation;
    o_right = right.step(3).observation;
  }
  EXPECT_GT(o_main[3], o_idle[3] + 0.1) << "the main engine slows the fall";
  // Gymnasium's left engine (action 1) pushes the hull's right side: it turns
  // counter-clockwise (positive angular velocity); the right engine the other way.
  EXPECT_GT(o_left[5], o_idle[5]);
  EXPECT_LT(o_right[5], o_idle[5]);
}

TEST(LunarLander_Reference, FallingWithoutEnginesCrashesWithMinus100) {
  LunarLander env;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    env.reset(seed);
    LunarLander::Step last;
    int steps = 0;
    while (!last.done() && steps < 1000) {
      last = env.step(1);  // spinning on the left engine: it lands on its hull
      ++steps;
    }
    EXPECT_TRUE(last.terminated) << "seed " << seed;
    EXPECT_EQ(last.reward, -100.0) << "seed " << seed;
  }
}

TEST(LunarLander_Reference, LeavingTheScreenSidewaysEndsTheEpisode) {
  LunarLanderContinuous env;
  env.reset(2);
  Eigen::VectorXf tilt(2);
  LunarLanderContinuous::Step last;
  int steps = 0;
  Eigen::VectorXf obs;
  // Full main engine, tilted by the right engine at first: it climbs away sideways.
  while (!last.done() && steps < 1000) {
    tilt << 1.f, (steps < 8 ? 1.f : 0.f);
    const auto step = env.step(tilt);
    last = step;
    obs = step.observation;
    ++steps;
  }
  ASSERT_TRUE(last.terminated);
  EXPECT_EQ(last.reward, -100.0);
  EXPECT_GE(std::abs(obs[0]), 1.0f) << "it left the screen rather than crashing";
}

TEST(LunarLander_Reference, HeuristicPilotLandsAbove200On100Seeds) {
  // Gymnasium's heuristic scores about 250 per episode on its own physics; this
  // checks engines, contacts, sleeping and the reward end to end.
  auto env = make("LunarLander-v3");
  double total = 0.0;
  int landed = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const double ret = play(*env, 1000 + seed, [](const Eigen::VectorXf& obs) {
      return Eigen::VectorXf::Constant(1, static_cast<float>(lunar_lander_heuristic(obs.data())));
    });
    total += ret;
    landed += ret > 100;
  }
  EXPECT_GT(total / 100, 200.0);
  EXPECT_GT(landed, 90);
}

TEST(LunarLander_Reference, ContinuousHeuristicPilotLandsAbove200) {
  auto env = make("LunarLander-v3", {{"continuous", "true"}});
  double total = 0.0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    total += play(*env, 2000 + seed, [](const Eigen::VectorXf& obs) {
      return Eigen::VectorXf(lunar_lander_heuristic_continuous(obs.data()));
    });
  }
  EXPECT_GT(total / 100, 200.0);
}

TEST(LunarLander_Reference, WindPushesTheLanderAndIsSeeded) {
  auto calm = make("LunarLander-v3");
  auto windy = make("LunarLander-v3", {{"enable_wind", "true"}, {"wind_power", "20"}});
  auto windy_again = make("LunarLander-v3", {{"enable_wind", "true"}, {"wind_power", "20"}});
  const auto noop = [](const Eigen::VectorXf&) { return Eigen::VectorXf::Zero(1).eval(); };
  calm->reset_flat(4);
  windy->reset_flat(4);
  windy_again->reset_flat(4);
  Eigen::VectorXf c, w, w2;
  for (int t = 0; t < 30; ++t) {
    c = calm->step_flat(noop(c)).observation;
    w = windy->step_flat(noop(w)).observation;
    w2 = windy_again->step_flat(noop(w)).observation;
  }
  EXPECT_GT(std::abs(w[2] - c[2]), 1e-3) << "the wind changes the horizontal speed";
  EXPECT_EQ(w, w2) << "the wind's phase comes from the seed";
}

TEST(LunarLander_Unit, KeywordsAreCheckedAndContinuousChangesTheActionSpace) {
  EXPECT_THROW(make("LunarLander-v3", {{"gravity", "-12.5"}}), std::invalid_argument);
  EXPECT_THROW(make("LunarLander-v3", {{"gravity", "0"}}), std::invalid_argument);
  EXPECT_THROW(make("LunarLander-v3", {{"continous", "true"}}), std::invalid_argument);
  auto env = make("LunarLander-v3", {{"continuous", "true"}});
  EXPECT_TRUE(std::holds_alternative<Box>(env->action_space()));
  EXPECT_EQ(env->max_episode_steps(), 1000);
  auto typed =
      make_env<Eigen::VectorXf, Eigen::VectorXf>("LunarLander-v3", {{"continuous", "true"}});
  EXPECT_EQ(typed->max_episode_steps(), 1000);
}

}  // namespace
}  // namespace rl

namespace rl {
namespace {

// A checkpoint mid-episode (the generator and the thrusts since the reset,
// replayed into a new world) continues exactly as the original.
TEST(LunarLanderCheckpoint_Unit, ALoadedEnvContinuesTheEpisodeExactly) {
  for (const bool wind : {false, true}) {
    const Kwargs kwargs{{"enable_wind", wind ? "true" : "false"}};
    auto original = make_env<Eigen::VectorXf, int>("LunarLander-v3", kwargs);
    original->reset(21);
    for (int t = 0; t < 40; ++t) original->step(t % 4);
    std::stringstream file;
    original->save(file);
    auto copy = make_env<Eigen::VectorXf, int>("LunarLander-v3", kwargs);
    copy->load(file);
    ASSERT_FALSE(file.fail());
    for (int t = 0; t < 300; ++t) {
      const auto a = original->step((t * 7) % 4);
      const auto b = copy->step((t * 7) % 4);
      ASSERT_EQ(a.observation, b.observation) << "wind " << wind << " step " << t;
      ASSERT_EQ(a.reward, b.reward);
      ASSERT_EQ(a.done(), b.done());
      if (a.done()) break;
    }
    EXPECT_EQ(original->reset().transpose(), copy->reset().transpose())
        << "the generators continue alike into the next episode";
  }
}

TEST(LunarLanderCheckpoint_Unit, ContinuousActionsToo) {
  auto original =
      make_env<Eigen::VectorXf, Eigen::VectorXf>("LunarLander-v3", {{"continuous", "true"}});
  original->reset(5);
  Eigen::VectorXf action(2);
  action << 0.8f, -0.7f;
  for (int t = 0; t < 25; ++t) original->step(action);
  std::stringstream file;
  original->save(file);
  auto copy =
      make_env<Eigen::VectorXf, Eigen::VectorXf>("LunarLander-v3", {{"continuous", "true"}});
  copy->load(file);
  for (int t = 0; t < 50; ++t) {
    const auto a = original->step(action);
    const auto b = copy->step(action);
    ASSERT_EQ(a.observation, b.observation) << t;
    if (a.done()) break;
  }
}

}  // namespace
}  // namespace rl
