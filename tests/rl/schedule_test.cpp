#include "rl/schedule.hpp"

#include <gtest/gtest.h>

#include "rl/config.hpp"

namespace rl {
namespace {

TEST(Schedule_Unit, ExponentialMatchesTheWorkshopsIterativeDecay) {
  // The workshop: epsilon = max(0.01, epsilon * 0.995) after every step.
  const auto schedule = Schedule::exponential(1.0, 0.01, 0.995, "step");
  double iterative = 1.0;
  int floor_step = -1;
  for (int step = 0; step < 2000; ++step) {
    ASSERT_NEAR(schedule.value(step, 0), iterative, 1e-12) << "step " << step;
    if (floor_step < 0 && iterative == 0.01) floor_step = step;
    iterative = std::max(0.01, iterative * 0.995);
  }
  EXPECT_EQ(floor_step, 919);  // ceil(log(0.01) / log(0.995))
}

TEST(Schedule_Unit, UnitSelectsTheCounter) {
  const auto per_episode = Schedule::exponential(1.0, 0.0, 0.5, "episode");
  EXPECT_DOUBLE_EQ(per_episode.value(/*steps=*/1000, /*episodes=*/2), 0.25);
}

TEST(Schedule_Unit, LinearReachesEndAndStays) {
  const auto schedule = Schedule::linear(1.0, 0.1, 100, "episode");
  EXPECT_DOUBLE_EQ(schedule.value(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(schedule.value(0, 50), 0.55);
  EXPECT_DOUBLE_EQ(schedule.value(0, 100), 0.1);
  EXPECT_DOUBLE_EQ(schedule.value(0, 1000), 0.1);
}

TEST(Schedule_Unit, ValidateNamesTheBadField) {
  Schedule schedule = Schedule::exponential(1.0, 0.1, -0.5, "step");
  try {
    schedule.validate("epsilon");
    FAIL() << "a negative decay was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("epsilon.decay"), std::string::npos) << error.what();
  }
  schedule = Schedule::linear(1, 0, 10, "fortnight");
  EXPECT_THROW(schedule.validate("alpha"), std::invalid_argument);
}

TEST(Schedule_Unit, BindsToConfigKeys) {
  Schedule schedule;
  Config config("test");
  bind_schedule(config, "epsilon", &schedule);
  config.load_string("epsilon:\n  kind: linear\n  duration: 50\n  end: 0.2\n", "inline");
  EXPECT_EQ(schedule.kind, "linear");
  EXPECT_DOUBLE_EQ(schedule.value(0, 25), 0.6);
}

}  // namespace
}  // namespace rl
