#include "rl/gae.hpp"

#include <stdexcept>

namespace rl {

void compute_gae(const RolloutSignals& r, double gamma, double lambda, float* advantages,
                 float* returns) {
  if (r.steps < 0 || r.envs <= 0) throw std::invalid_argument("compute_gae: empty rollout shape");
  if (!(gamma >= 0 && gamma <= 1) || !(lambda >= 0 && lambda <= 1)) {
    throw std::invalid_argument("compute_gae: gamma and lambda must be in [0, 1]");
  }
  std::vector<double> running(static_cast<std::size_t>(r.envs), 0.0);  // A_{t+1} per env
  for (int t = r.steps - 1; t >= 0; --t) {
    for (int i = 0; i < r.envs; ++i) {
      const std::size_t k = static_cast<std::size_t>(t) * static_cast<std::size_t>(r.envs) +
                            static_cast<std::size_t>(i);
      const bool terminated = r.terminated[k] != 0;
      const bool done = terminated || r.truncated[k] != 0;
      const double delta =
          r.rewards[k] + (terminated ? 0.0 : gamma * r.next_values[k]) - r.values[k];
      double& advantage = running[static_cast<std::size_t>(i)];
      advantage = delta + (done ? 0.0 : gamma * lambda * advantage);
      advantages[k] = static_cast<float>(advantage);
      returns[k] = static_cast<float>(advantage + r.values[k]);
    }
  }
}

}  // namespace rl
