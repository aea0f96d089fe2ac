#pragma once
// REINFORCE (Williams, "Simple Statistical Gradient-Following Algorithms for
// Connectionist Reinforcement Learning", 1992): play whole episodes with the
// current policy, then step along  sum_t w_t grad log pi(a_t|s_t).
//
// The weights w_t, by option:
// - reward_to_go (default): G_t = sum_{k>=t} gamma^(k-t) r_k, the return from
//   step t on (what the workshop's Python computes); off: the whole episode's
//   discounted return G_0 for every step, the textbook form, noisier.
// - baseline "value": w_t = G_t - V(s_t), with V a critic fitted to G_t by MSE
//   in the same step (vf_coef). A truncated episode (time limit) then ends with
//   G_T = V(s_T) of its final observation; without a critic it ends with 0.
// - normalize: w standardised over the batch (zero mean, unit std), as the
//   workshop does per episode.
// - reduction "sum": the policy loss sums over each episode's steps and
//   averages over episodes (the workshop's loss); "mean": averages over steps.
//
// One update per collect(): every env of the vector env plays one episode from
// a fresh reset, all of them under the same policy (so the batch is on-policy
// however long the episodes), with one batched forward pass per step over the
// envs still running. A VectorEnv of one env is the workshop's algorithm.
//
// Hooks for subclasses: make_network(), compute_loss(), learn(), export_policy()
// (PolicyGradientAgent's two-phase construction makes them all take effect).

#include <torch/torch.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agents/policy_gradient/policy_gradient_agent.hpp"
#include "rl/schedule.hpp"
#include "rl/vector_env.hpp"

namespace rl {

class Config;

struct ReinforceConfig {
  std::vector<int> hidden = {128, 128};  ///< the policy's (and the critic's) layer widths
  std::string activation = "relu";       ///< relu | tanh
  bool orthogonal_init = false;          ///< false: LibTorch's default, as the workshop
  double log_std_init = 0.0;             ///< Gaussian policies: initial log std
  double gamma = 0.99;
  /// Adam's step size; unit progress runs from 0 to 1 over max_episodes.
  Schedule learning_rate = Schedule::constant(1e-3);
  bool reward_to_go = true;
  std::string baseline = "none";  ///< none | value
  bool normalize = true;          ///< standardise the weights over the batch
  std::string reduction = "sum";  ///< sum (over steps, mean over episodes) | mean (over steps)
  double ent_coef = 0.0;          ///< entropy bonus
  double vf_coef = 0.5;           ///< critic loss weight (baseline "value")
  double max_grad_norm = 0.0;     ///< global gradient-norm clip; 0 = off
  int max_episodes = 1000;        ///< the run's length (for annealing)

  void validate() const;
  void bind(Config& config, const std::string& prefix = "");
};

/// The episodes of one update, steps concatenated episode after episode.
struct EpisodeBatch {
  torch::Tensor observations;  ///< [T, obs]
  torch::Tensor actions;       ///< [T] int64 or [T, dims]
  torch::Tensor returns;       ///< [T] G_t (reward_to_go) or G_0 of the step's episode
  torch::Tensor episode_of;    ///< [T] int64: which episode each step belongs to
  int episodes = 0;
};

class Reinforce : public PolicyGradientAgent {
 public:
  Reinforce(int observation_size, const Space& action_space, ReinforceConfig config,
            std::uint64_t seed);

  /// The first collect() resets the envs with `seed`; later ones continue
  /// each env's own random stream.
  template <class Act>
  void begin(VectorEnv<Act>& env, std::uint64_t seed);
  /// Plays one episode on every env of `env`; they are in finished_episodes().
  template <class Act>
  void collect(VectorEnv<Act>& env);

  // --- hooks -------------------------------------------------------------------
  ActorCritic make_network() const override;
  /// The loss of one batch of whole episodes; fills `stats`.
  virtual torch::Tensor compute_loss(const EpisodeBatch& batch, UpdateStats& stats);
  /// One gradient step on the episodes of the last collect().
  virtual void learn();

  /// Checkpoints between updates: the learner, the counters, `env`.
  template <class Act>
  void save_checkpoint(const std::filesystem::path& dir, const VectorEnv<Act>& env,
                       const std::function<void(const std::filesystem::path&)>& extra = {});
  template <class Act>
  void load_checkpoint(const std::filesystem::path& dir, VectorEnv<Act>& env);

  const ReinforceConfig& config() const { return config_; }
  std::int64_t episodes() const { return episodes_; }

 protected:
  /// The batch of the last collect(), with returns computed from its rewards.
  EpisodeBatch batch() const;

  ReinforceConfig config_;
  std::optional<std::uint64_t> first_seed_;

  // The last collect(), one entry per env: its episode's steps.
  struct Trajectory {
    std::vector<float> observations;  ///< steps x observation_size
    std::vector<float> actions;       ///< steps x action values (1 when discrete)
    std::vector<float> rewards;
    float tail_value = 0;  ///< V(s_T) of a truncated episode's final observation, else 0
  };
  std::vector<Trajectory> trajectories_;
  std::int64_t episodes_ = 0;
};

}  // namespace rl
