#include "apps/windy_mountain_car/ppo_learner.hpp"

#include <stdexcept>

#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/torch_files.hpp"

namespace rl::app {

void PpoLearnerConfig::bind(Config& binder) {
  agent.bind(binder, "ppo.");
  binder.bind("ppo.num_envs", &num_envs, "PPO: envs stepped side by side");
}

void PpoLearnerConfig::validate() const {
  if (num_envs < 1) throw std::invalid_argument("ppo.num_envs must be at least 1");
  agent.validate();
}

int LearnedPpo::act(const Eigen::VectorXf& observation) const {
  torch::NoGradGuard no_grad;
  const auto input = torch::from_blob(const_cast<float*>(observation.data()),
                                      {1, static_cast<std::int64_t>(observation.size())});
  return static_cast<int>(policy_.forward({input}).toTensor().item<std::int64_t>());
}

void LearnedPpo::save(const std::filesystem::path& path) const { rl::save_module(policy_, path); }

}  // namespace rl::app
