#pragma once
// What REINFORCE, A2C and PPO share: an actor-critic network, one flat tensor
// of parameters and an optimizer over it (Adam or RMSprop), the agent's own
// generators (initial weights; sampling and minibatches), the deterministic
// policy and its TorchScript export, best-policy snapshots, counters, and the
// learner part of checkpoints.
//
// Two-phase construction: the network is built on first use (begin(),
// load_checkpoint(), or any accessor that needs it), by the virtual
// make_network(), so that a subclass's override is the one that runs. (In a
// constructor C++ calls the constructing class's own version.) The network a
// subclass makes is the one trained, checkpointed, exported and sampled.

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/policy_gradient/actor_critic.hpp"
#include "agents/policy_gradient/policy_export.hpp"
#include "rl/flat_parameters.hpp"
#include "rl/spaces.hpp"
#include "rl/wrappers.hpp"

namespace rl {

enum class OptimizerKind { kAdam, kRmsprop };

/// The optimizer over the flat parameters.
struct OptimizerSettings {
  OptimizerKind kind = OptimizerKind::kAdam;
  double learning_rate = 3e-4;  ///< the first step's (annealing sets later ones)
  double eps = 1e-5;            ///< Adam's / RMSprop's epsilon (PyTorch's Adam default: 1e-8)
};

/// "adam" or "rmsprop" (as configs spell them); throws naming `text` otherwise.
OptimizerKind parse_optimizer(const std::string& text);

class PolicyGradientAgent {
 public:
  virtual ~PolicyGradientAgent() = default;
  PolicyGradientAgent(const PolicyGradientAgent&) = delete;
  PolicyGradientAgent& operator=(const PolicyGradientAgent&) = delete;

  // --- hooks -------------------------------------------------------------------
  /// The actor-critic to train (each algorithm builds its configured MLP). A
  /// subclass may return another ActorCriticImpl, including a class derived
  /// from it that overrides policy_output() and value().
  virtual ActorCritic make_network() const = 0;
  /// Saves the deterministic policy as TorchScript atomically to `path`
  /// (agents/policy_gradient/policy_export.hpp). The built-in export writes out
  /// the built-in MLP; for a network of a derived class, override this (the
  /// built-in one refuses such a network rather than export the wrong function).
  virtual void export_policy(const std::filesystem::path& path,
                             const PolicyExportOptions& options = {});

  /// Deterministic actions (argmax, or the Gaussian mean) for [B, obs].
  torch::Tensor act_deterministic(const torch::Tensor& observations);
  /// A copy of all parameters, and putting one back (best-policy keeping).
  torch::Tensor parameters_snapshot() { return built().flat_->snapshot(); }
  void restore_parameters(const torch::Tensor& snapshot) { built().flat_->restore(snapshot); }

  ActorCritic network() { return built().network_; }
  const UpdateStats& last_stats() const { return stats_; }
  const std::vector<EpisodeRecord>& finished_episodes() const { return finished_; }
  std::int64_t env_steps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  bool continuous() const { return actions_.continuous; }
  int observation_size() const { return observation_size_; }
  /// The action space's bounds (continuous), for turning policy outputs into env actions.
  const PolicyActions& actions() const { return actions_; }

 protected:
  /// `name` labels the generators derived from `seed` ("ppo": "ppo" for
  /// sampling, "ppo_network" for the initial weights).
  PolicyGradientAgent(int observation_size, const Space& action_space, std::uint64_t seed,
                      const std::string& name, OptimizerSettings optimizer);

  /// This agent with its network, parameters and optimizer built (on the first call).
  PolicyGradientAgent& built();
  /// Called once by built(), after the network and optimizer exist.
  virtual void on_built() {}
  /// Whether the network is exactly the built-in class (not one derived from it).
  bool network_is_builtin() const;
  void set_learning_rate(double lr);
  /// Zeroes the flat gradient in place (not through the optimizer, which could
  /// unset the gradients that are views of it).
  void zero_grad() { flat_->zero_grad(); }

  int observation_size_;
  PolicyActions actions_;
  at::Generator generator_;       ///< sampling actions and minibatch orders
  at::Generator init_generator_;  ///< the network's initial weights
  OptimizerSettings optimizer_settings_;
  ActorCritic network_{nullptr};
  std::optional<FlatParameters> flat_;
  std::unique_ptr<torch::optim::Optimizer> optimizer_;

  std::vector<EpisodeRecord> finished_;
  std::int64_t env_steps_ = 0;
  std::int64_t updates_ = 0;
  UpdateStats stats_;
};

}  // namespace rl
