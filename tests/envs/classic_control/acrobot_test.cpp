// Acrobot-v1 against Gymnasium 1.2's acrobot.py, run line by line in Python
// with Debian 12's numpy 1.24 and the C library's sin and cos (math.sin; see
// the header on numpy's AVX-512 sine): seeded resets, eight steps, and whole
// chaotic episodes of a simple policy that end on the same step, in the same
// state.
#include "envs/classic_control/acrobot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "envs/registry.hpp"
#include "rl/env_checker.hpp"

namespace rl {
namespace {

std::vector<double> as_doubles(std::initializer_list<double> values) { return values; }

TEST(Acrobot_Reference, SeededResetsAndEightStepsMatchGymnasium) {
  struct Case {
    std::uint64_t seed;
    std::vector<double> start, after;  ///< after actions 2, 0, 1, 2, 2, 2, 0, 0
  };
  const std::vector<Case> cases{
      {0,
       as_doubles(
           {0.02739233709871769, -0.046042658388614655, -0.09180529415607452, -0.0966944694519043}),
       as_doubles(
           {-0.03701219319396948, 0.14276950256331217, 0.4626268939328209, -0.7058108547256859})},
      {1,
       as_doubles(
           {0.0023643248714506626, 0.0900927409529686, -0.07116807997226715, 0.08972989022731781}),
       as_doubles(
           {-0.03389819406929906, 0.06169078654421453, 0.2941904020290109, -0.6492100694070553})},
      {12345,
       as_doubles({-0.054532796144485474, -0.036648333072662354, 0.05947308987379074,
                   0.035250935703516006}),
       as_doubles(
           {-0.012948049533747192, 0.26464824320442193, 0.22055238258593376, -0.6319099893554462})},
  };
  for (const auto& c : cases) {
    Acrobot env;
    const auto first = env.reset(c.seed);
    EXPECT_EQ(env.state(), c.start) << c.seed;
    EXPECT_EQ(first[0], static_cast<float>(std::cos(c.start[0])));
    EXPECT_EQ(first[4], static_cast<float>(c.start[2]));
    for (int action : {2, 0, 1, 2, 2, 2, 0, 0}) {
      const auto step = env.step(action);
      EXPECT_EQ(step.reward, -1.0);
      EXPECT_FALSE(step.done());
    }
    EXPECT_EQ(env.state(), c.after) << c.seed;
  }
}

TEST(Acrobot_Reference, APolicysWholeEpisodeEndsWhereGymnasiumsDoes) {
  // Push with the second link's speed: the tip passes the bar at step 122
  // (seed 0) and 82 (seed 3).
  struct Case {
    std::uint64_t seed;
    int steps;
    std::vector<double> end;
  };
  const std::vector<Case> cases{
      {0, 122,
       as_doubles(
           {-2.10776278238447, -1.8417837460245394, 0.31469725900242573, 16.905812561295033})},
      {3, 82,
       as_doubles(
           {2.1172525709366625, 1.8150804945147456, 1.5072348008647152, -2.9949846388449695})},
  };
  for (const auto& c : cases) {
    Acrobot env;
    env.reset(c.seed);
    int steps = 0;
    StepResult<Eigen::VectorXf> step{Eigen::VectorXf()};
    do {
      step = env.step(env.state()[3] > 0 ? 2 : 0);
      ++steps;
    } while (!step.done() && steps < 500);
    EXPECT_EQ(steps, c.steps) << c.seed;
    EXPECT_TRUE(step.terminated);
    EXPECT_EQ(step.reward, 0.0) << "the goal step pays 0";
    EXPECT_EQ(env.state(), c.end) << c.seed;
  }
}

TEST(Acrobot_Unit, AnglesWrapSpeedsAreBoundedAndTheRegistryTruncatesAt500) {
  Acrobot env;
  env.reset(0);
  env.set_state({3.1, -3.1, 12.5, 28.0});
  env.step(2);
  const auto s = env.state();
  EXPECT_LE(std::abs(s[0]), 3.14159265358979323846);
  EXPECT_LE(std::abs(s[1]), 3.14159265358979323846);
  EXPECT_LE(std::abs(s[2]), Acrobot::kMaxVelocity1);
  EXPECT_LE(std::abs(s[3]), Acrobot::kMaxVelocity2);
  auto registered = make_env<Eigen::VectorXf, int>("Acrobot-v1");
  registered->reset(0);
  int steps = 0;
  for (;;) {
    ++steps;
    if (registered->step(1).done()) break;
  }
  EXPECT_EQ(steps, 500) << "hanging still never reaches the bar";
  for (const auto& r : check_env([] {
         return make("Acrobot-v1", {{"torque_noise_max", "0.1"}});
       })) {
    EXPECT_NE(r.status, CheckResult::Status::kFail) << r.name << ": " << r.detail;
  }
  EXPECT_THROW(make("Acrobot-v1", {{"torque_noise_max", "-1"}}), std::invalid_argument);
}

}  // namespace
}  // namespace rl
