#pragma once
// The actor-critic networks of the policy-gradient family: separate MLPs for the
// policy and the value (as Stable-Baselines3's and CleanRL's defaults), with a
// categorical head for discrete actions or a diagonal Gaussian with a learned,
// state-independent log standard deviation for continuous ones. Orthogonal
// initialisation with gains sqrt(2) (hidden), 0.01 (policy head) and 1 (value
// head), the choice of "The 37 Implementation Details of PPO" (Huang et al. 2022);
// or LibTorch's default initialisation (orthogonal_init = false), as a plain
// PyTorch script gets.

#include <torch/torch.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rl/spaces.hpp"

namespace rl {

struct ActorCriticOptions {
  int observation_size = 4;
  int num_actions = 2;      ///< discrete: actions; continuous: action dimensions
  bool continuous = false;  ///< Gaussian head instead of categorical
  std::vector<int> hidden = {64, 64};
  std::string activation = "tanh";  ///< tanh | relu
  double log_std_init = 0.0;        ///< continuous: initial log standard deviation
  bool orthogonal_init = true;      ///< false: LibTorch's default Linear initialisation
};

/// What the policy says about a batch of (observation, action) pairs.
struct PolicyEvaluation {
  torch::Tensor log_prob;  ///< [B]
  torch::Tensor entropy;   ///< [B]
  torch::Tensor value;     ///< [B]
};

/// The actor-critic MLPs. A custom network derives from this class and
/// overrides value() and policy_output() (it may register modules of its own);
/// sampling, the deterministic action and evaluate() are built on those two.
class ActorCriticImpl : public torch::nn::Module {
 public:
  explicit ActorCriticImpl(ActorCriticOptions options);

  /// V(s): [B, obs] -> [B].
  virtual torch::Tensor value(const torch::Tensor& observations);
  /// Discrete: logits [B, actions]; continuous: means [B, dims].
  virtual torch::Tensor policy_output(const torch::Tensor& observations);
  /// Samples actions (discrete: int64 [B]; continuous: float [B, dims], not
  /// clipped) with `generator`, and their log-probabilities [B].
  std::pair<torch::Tensor, torch::Tensor> sample(const torch::Tensor& observations,
                                                 at::Generator& generator);
  /// The most likely action: argmax, or the Gaussian's mean.
  torch::Tensor deterministic(const torch::Tensor& observations);
  /// Log-probabilities, entropies and values for stored actions, with gradients.
  PolicyEvaluation evaluate(const torch::Tensor& observations, const torch::Tensor& actions);

  const ActorCriticOptions& options() const { return options_; }
  std::vector<torch::nn::Linear> actor_layers() const { return actor_; }  ///< hidden..., head
  std::vector<torch::nn::Linear> critic_layers() const { return critic_; }
  torch::Tensor log_std() const { return log_std_; }  ///< continuous only

 private:
  torch::Tensor run(const std::vector<torch::nn::Linear>& layers, torch::Tensor x) const;
  torch::Tensor log_prob_of(const torch::Tensor& output, const torch::Tensor& actions) const;

  ActorCriticOptions options_;
  std::vector<torch::nn::Linear> actor_;
  std::vector<torch::nn::Linear> critic_;
  torch::Tensor log_std_;
};
TORCH_MODULE(ActorCritic);

/// What a policy head needs of an action space: Discrete(n) gives n
/// categorical actions, a Box its dimensions and bounds.
struct PolicyActions {
  explicit PolicyActions(const Space& space);
  bool continuous = false;
  int dims = 0;               ///< discrete: number of actions; continuous: dimensions
  Eigen::VectorXf low, high;  ///< continuous only
};

/// The built-in MLP of a policy-gradient config, for `actions`.
ActorCriticOptions actor_critic_options(int observation_size, const PolicyActions& actions,
                                        const std::vector<int>& hidden,
                                        const std::string& activation, double log_std_init);

/// A batch of policy actions as a vector env takes them: [B] integers -> ints,
/// or [B, dims] floats -> vectors clipped to the Box [low, high].
template <class Act>
std::vector<Act> to_env_actions(const torch::Tensor& actions, const Eigen::VectorXf& low,
                                const Eigen::VectorXf& high);
template <>
std::vector<int> to_env_actions<int>(const torch::Tensor&, const Eigen::VectorXf&,
                                     const Eigen::VectorXf&);
template <>
std::vector<Eigen::VectorXf> to_env_actions<Eigen::VectorXf>(const torch::Tensor&,
                                                             const Eigen::VectorXf&,
                                                             const Eigen::VectorXf&);

/// What one learn() did, for logs.
struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0, learning_rate = 0;
  int epochs = 0;  ///< epochs run (PPO: fewer than n_epochs after a KL stop)
  /// The gradient's global norm before clipping, averaged over the update's
  /// optimizer steps, and the fraction of those steps that max_grad_norm clipped.
  double grad_norm = 0, grad_clipped = 0;
};

/// The gradient norms of one update's optimizer steps, into UpdateStats.
class GradientNorms {
 public:
  explicit GradientNorms(double max_norm) : max_norm_(max_norm) {}
  /// One step's norm before clipping.
  void add(double norm) {
    sum_ += norm;
    ++steps_;
    if (max_norm_ > 0 && norm > max_norm_) ++clipped_;
  }
  void write(UpdateStats& stats) const {
    stats.grad_norm = steps_ > 0 ? sum_ / steps_ : 0.0;
    stats.grad_clipped = steps_ > 0 ? static_cast<double>(clipped_) / steps_ : 0.0;
  }

 private:
  double max_norm_;
  double sum_ = 0;
  int steps_ = 0, clipped_ = 0;
};

}  // namespace rl
