// Pendulum-v1 against Gymnasium 1.2's pendulum.py, run line by line with
// Debian 12's numpy 1.24: seeded resets and three steps from each. numpy's sin
// on an AVX-512 machine (SVML) can differ from the C library's in the last
// bit; the expected steps use the C library's (Python's math.sin), as numpy
// does on machines without AVX-512 and as this env does everywhere.
#include "envs/classic_control/pendulum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "envs/registry.hpp"
#include "rl/env_checker.hpp"

namespace rl {
namespace {

struct Step {
  float torque;
  double reward, theta, theta_dot;
};
struct Case {
  std::uint64_t seed;
  double theta, theta_dot;
  std::vector<Step> steps;  ///< torques 1.5, -3.0 (clipped to -2), 0.3
};

const std::vector<Case> kCases{
    {0,
     0.8605556614246863,
     -0.4604265724722594,
     {{1.5f, -0.7640053092739346, 0.8772170195591026, 0.333227162688325},
      {-3.0f, -0.7846137335994863, 0.9077144795937281, 0.6099492006925109},
      {0.3f, -0.8612393792138079, 0.9700156503596388, 1.2460234153182137}}},
    {1,
     0.07427745862364432,
     0.9009273926518706,
     {{1.5f, -0.08893415754263699, 0.1333566724160572, 1.1815842758482575},
      {-3.0f, -0.16139814217106868, 0.1824219520028756, 0.9813055917363676},
      {0.3f, -0.12966383501699819, 0.24054017673728917, 1.1623644946882719}}},
    {12345,
     -1.7131982974314244,
     -0.36648332058049427,
     {{1.5f, -2.950729408748302, -1.7573928870191426, -0.8838917917543639},
      {-3.0f, -3.170556229298551, -1.8534365259674344, -1.920872778965832},
      {0.3f, -3.8042921790945763, -1.983242256911858, -2.596114618888473}}},
};

TEST(Pendulum_Reference, SeededResetsAndStepsMatchGymnasium) {
  for (const auto& c : kCases) {
    Pendulum env;
    const auto first = env.reset(c.seed);
    EXPECT_EQ(env.state()[0], c.theta) << c.seed;
    EXPECT_EQ(env.state()[1], c.theta_dot) << c.seed;
    EXPECT_EQ(first[0], static_cast<float>(std::cos(c.theta)));
    EXPECT_EQ(first[2], static_cast<float>(c.theta_dot));
    for (const auto& step : c.steps) {
      const auto result = env.step(Eigen::VectorXf::Constant(1, step.torque));
      EXPECT_EQ(result.reward, step.reward) << c.seed;
      EXPECT_EQ(env.state()[0], step.theta) << c.seed;
      EXPECT_EQ(env.state()[1], step.theta_dot) << c.seed;
      EXPECT_FALSE(result.done());
    }
  }
}

TEST(Pendulum_Reference, AnglesNormaliseWithPythonsModulo) {
  // ((x + pi) % (2 pi)) - pi in Python, for -7, 10 and pi.
  EXPECT_EQ(normalize_angle(-7.0), -0.7168146928204138);
  EXPECT_EQ(normalize_angle(10.0), -2.5663706143591725);
  EXPECT_EQ(normalize_angle(3.14159265358979323846), -3.141592653589793);
}

TEST(Pendulum_Unit, SpeedIsClippedAndTheRegistryTruncatesAt200) {
  Pendulum env;
  env.reset(0);
  env.set_state({3.0, 7.99});
  env.step(Eigen::VectorXf::Constant(1, 2.0f));
  EXPECT_EQ(env.state()[1], Pendulum::kMaxSpeed);
  auto registered = make_env<Eigen::VectorXf, Eigen::VectorXf>("Pendulum-v1", {{"g", "9.81"}});
  registered->reset(1);
  int steps = 0;
  for (;; ++steps) {
    if (registered->step(Eigen::VectorXf::Zero(1)).truncated) break;
  }
  EXPECT_EQ(steps + 1, 200);
  const auto results = check_env([] { return make("Pendulum-v1"); });
  for (const auto& r : results) {
    EXPECT_NE(r.status, CheckResult::Status::kFail) << r.name << ": " << r.detail;
  }
  EXPECT_THROW(env.set_state({1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace rl
