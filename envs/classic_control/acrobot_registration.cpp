// Registry entry for Acrobot-v1 (Gymnasium's gymnasium/envs/__init__.py:
// limit 500, reward threshold -100).

#include <memory>

#include "envs/classic_control/acrobot.hpp"
#include "envs/registry_entries.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_acrobot(const KwargReader& kw) {
  AcrobotParams params;
  params.torque_noise_max = kw.number("torque_noise_max", params.torque_noise_max);
  return std::make_unique<Acrobot>(params);
}

}  // namespace

void register_acrobot(std::vector<EnvSpec>& specs) {
  specs.push_back({"Acrobot-v1",
                   "Swing a two-link arm's tip above a bar with a torque at its middle joint",
                   {{"torque_noise_max", "0", "uniform noise in [-max, max] added to the torque"}},
                   {},
                   500,
                   -100.0,
                   build_acrobot,
                   limit_env<Eigen::VectorXf, int>});
}

}  // namespace rl
