// Registry entry for Pendulum-v1 (Gymnasium's gymnasium/envs/__init__.py:
// limit 200, no reward threshold).

#include <memory>

#include "envs/classic_control/pendulum.hpp"
#include "envs/registry_entries.hpp"

namespace rl {
namespace {

std::unique_ptr<AnyEnv> build_pendulum(const KwargReader& kw) {
  PendulumParams params;
  params.g = kw.number("g", params.g);
  return std::make_unique<Pendulum>(params);
}

}  // namespace

void register_pendulum(std::vector<EnvSpec>& specs) {
  specs.push_back({"Pendulum-v1",
                   "Swing a pendulum up and hold it upright with a limited torque",
                   {{"g", "10.0", "gravity"}},
                   {},
                   200,
                   std::nullopt,
                   build_pendulum,
                   limit_env<Eigen::VectorXf, Eigen::VectorXf>});
}

}  // namespace rl
