// Registry entry for LunarLander-v3 (Gymnasium's gymnasium/envs/__init__.py:
// limit 1000 steps, reward threshold 200). `continuous=true` gives the Box
// action version, as Gymnasium's keyword does.

#include <memory>

#include "envs/box2d/lunar_lander.hpp"
#include "envs/registry_entries.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_lunar_lander(const KwargReader& kw) {
  LunarLanderParams params;
  params.gravity = kw.number("gravity", params.gravity);
  if (!(params.gravity > -12.0 && params.gravity < 0.0)) {
    kw.fail("gravity", "must be between -12 and 0 (exclusive)");
  }
  params.enable_wind = kw.boolean("enable_wind", false);
  params.wind_power = kw.number("wind_power", params.wind_power);
  params.turbulence_power = kw.number("turbulence_power", params.turbulence_power);
  if (kw.boolean("continuous", false)) return std::make_unique<LunarLanderContinuous>(params);
  return std::make_unique<LunarLander>(params);
}

// The TimeLimit for whichever action version build_lunar_lander made.
std::unique_ptr<AnyEnv> limit_lunar_lander(std::unique_ptr<AnyEnv> env, int steps) {
  if (dynamic_cast<LunarLanderContinuous*>(env.get()) != nullptr) {
    return limit_env<Eigen::VectorXf, Eigen::VectorXf>(std::move(env), steps);
  }
  return limit_env<Eigen::VectorXf, int>(std::move(env), steps);
}

}  // namespace

void register_lunar_lander(std::vector<EnvSpec>& specs) {
  specs.push_back({"LunarLander-v3",
                   "Land a Box2D lunar module on the pad with its main and side engines",
                   {{"continuous", "false", "actions [main, lateral] in [-1, 1]^2 instead of 0-3"},
                    {"gravity", "-10.0", "gravity, between -12 and 0"},
                    {"enable_wind", "false", "wind and turbulence while no leg touches"},
                    {"wind_power", "15.0", "largest wind force (Gymnasium advises 0-20)"},
                    {"turbulence_power", "1.5", "largest turbulence torque (advised 0-2)"}},
                   {},
                   1000,
                   200.0,
                   build_lunar_lander,
                   limit_lunar_lander});
}

}  // namespace rl
