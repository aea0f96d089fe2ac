#pragma once
// PPO as the windy app's second learner: a vector of envs whose observations
// are normalised with running statistics (the car's position, speed and wind
// differ in scale by a thousand), trained for ppo.total_steps env steps. The
// result is the exported TorchScript policy, which normalises raw
// observations itself, so that it drives an env like any other policy.

#include <torch/script.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "agents/policy_gradient/ppo.hpp"
#include "envs/registry.hpp"
#include "rl/wrappers.hpp"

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

/// Called for every training episode that ends: its record, the env steps and
/// seconds of training so far.
using EpisodeCallback = std::function<void(const EpisodeRecord&, std::int64_t, double)>;

/// Trains PPO on `env_id` with `kwargs`; returns the exported policy and the
/// env steps taken.
std::pair<LearnedPpo, std::int64_t> train_ppo(const PpoLearnerConfig& config,
                                              const std::string& env_id, const Kwargs& kwargs,
                                              std::uint64_t seed,
                                              const EpisodeCallback& on_episode);

}  // namespace rl::app
