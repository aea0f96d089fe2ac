// Registry entries for MountainCar-v0, MountainCarContinuous-v0 (Gymnasium's
// gymnasium/envs/__init__.py: limits 200 and 999, thresholds -110 and 90) and
// the workshop's WindyMountainCar-v0 (200 steps, no threshold).

#include <memory>

#include "envs/classic_control/mountain_car.hpp"
#include "envs/classic_control/windy_mountain_car.hpp"
#include "envs/registry_entries.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_mountain_car(const KwargReader& kw) {
  return std::make_unique<MountainCar>(kw.number("goal_velocity", 0.0));
}

std::unique_ptr<AnyEnv> build_mountain_car_continuous(const KwargReader& kw) {
  return std::make_unique<MountainCarContinuous>(kw.number("goal_velocity", 0.0));
}

std::unique_ptr<AnyEnv> build_windy_mountain_car(const KwargReader& kw) {
  using Params = WindyMountainCarParams;
  Params params;
  params.wind_strength = kw.number("wind_strength", params.wind_strength);
  if (!(params.wind_strength >= 0)) kw.fail("wind_strength", "must be >= 0");
  const std::string wind = kw.text("wind", "velocity");
  if (wind != "velocity" && wind != "force") kw.fail("wind", "is not one of velocity, force");
  params.wind = wind == "force" ? Params::Wind::kForce : Params::Wind::kVelocity;
  params.gust_persistence = kw.number("gust_persistence", 0.0);
  if (!(params.gust_persistence >= 0 && params.gust_persistence < 1)) {
    kw.fail("gust_persistence", "must be in [0, 1)");
  }
  params.observe_wind = kw.boolean("observe_wind", false);
  const std::string reward = kw.text("reward", "progress");
  if (reward != "progress" && reward != "sparse") {
    kw.fail("reward", "is not one of progress, sparse");
  }
  params.reward = reward == "sparse" ? Params::Reward::kSparse : Params::Reward::kProgress;
  params.random_start = kw.boolean("random_start", false);
  return std::make_unique<WindyMountainCar>(params);
}

}  // namespace

void register_mountain_car(std::vector<EnvSpec>& specs) {
  const KeywordSpec goal_velocity{"goal_velocity", "0",
                                  "the least velocity that counts at the goal"};
  specs.push_back({"MountainCar-v0",
                   "Drive an underpowered car up a hill by swinging back and forth",
                   {goal_velocity},
                   {},
                   200,
                   -110.0,
                   build_mountain_car,
                   limit_env<Eigen::VectorXf, int>});
  specs.push_back({"MountainCarContinuous-v0",
                   "Mountain Car with a continuous throttle and an energy cost",
                   {goal_velocity},
                   {},
                   999,
                   90.0,
                   build_mountain_car_continuous,
                   limit_env<Eigen::VectorXf, Eigen::VectorXf>});
  specs.push_back(
      {"WindyMountainCar-v0",
       "The workshop's Mountain Car with random wind and a reward for progress",
       {{"wind_strength", "0.1", "the wind's standard deviation (velocity units, or pushes)"},
        {"wind", "velocity", "velocity (the workshop's: added to the velocity), or force"},
        {"gust_persistence", "0", "AR(1) coefficient of the wind in [0, 1); 0 = independent"},
        {"observe_wind", "false", "append the last wind to the observation"},
        {"reward", "progress", "progress (the workshop's), or sparse (-1 per step)"},
        {"random_start", "false", "start uniform in [-0.6, -0.4] instead of at -0.5"}},
       {},
       200,
       std::nullopt,
       build_windy_mountain_car,
       limit_env<Eigen::VectorXf, int>});
}

}  // namespace rl
