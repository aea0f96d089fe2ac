// Registry entries for CartPole-v1 and CartPole-v0 (Gymnasium's
// gymnasium/envs/__init__.py: limits 500 and 200, thresholds 475 and 195).

#include <memory>

#include "envs/classic_control/cart_pole.hpp"
#include "envs/registry_entries.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_cart_pole(const KwargReader& kw) {
  CartPoleParams params;
  const std::string integrator = kw.text("kinematics_integrator", "euler");
  if (integrator != "euler" && integrator != "semi-implicit") {
    kw.fail("kinematics_integrator", "is not one of euler, semi-implicit");
  }
  params.semi_implicit = integrator == "semi-implicit";
  params.sutton_barto_reward = kw.boolean("sutton_barto_reward", false);
  return std::make_unique<CartPole>(params);
}

}  // namespace

void register_cart_pole(std::vector<EnvSpec>& specs) {
  EnvSpec v1{"CartPole-v1",
             "Balance a pole on a cart by pushing it left or right",
             {{"kinematics_integrator", "euler", "euler, or semi-implicit (semi-implicit Euler)"},
              {"sutton_barto_reward", "false", "0 per step and -1 on termination"}},
             {},
             500,
             475.0,
             build_cart_pole,
             limit_env<Eigen::VectorXf, int>};
  EnvSpec v0 = v1;
  v0.id = "CartPole-v0";
  v0.max_episode_steps = 200;
  v0.reward_threshold = 195.0;
  specs.push_back(std::move(v1));
  specs.push_back(std::move(v0));
}

}  // namespace rl
