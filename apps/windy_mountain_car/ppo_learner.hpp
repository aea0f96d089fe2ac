#pragma once
// PPO as the windy app's second learner: its settings (under "ppo.") and its
// exported TorchScript policy, which normalises raw observations itself, as a
// driver of one car.

#include <torch/script.h>

#include <Eigen/Core>
#include <filesystem>

#include "agents/policy_gradient/ppo.hpp"

namespace rl::app {

struct PpoLearnerConfig {
  PpoConfig agent;
  int num_envs = 16;

  void bind(Config& binder);  ///< under "ppo."
  void validate() const;
};

class LearnedPpo {
 public:
  explicit LearnedPpo(torch::jit::Module policy) : policy_(std::move(policy)) {}
  /// The deterministic action for one raw observation.
  int act(const Eigen::VectorXf& observation) const;
  void save(const std::filesystem::path& path) const;

 private:
  mutable torch::jit::Module policy_;
};

}  // namespace rl::app
