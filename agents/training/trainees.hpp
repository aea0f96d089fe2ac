#pragma once
// The library's agents as rl::Trainee (rl/trainee.hpp), so that rl::TrainingRun
// trains any of them: DQN, SAC, TD3, A2C and PPO (RolloutAgent), REINFORCE. Each adapter
// owns the agent's training envs, the envs of its greedy checks and of the
// final evaluation, made from one env factory, and the best parameters seen.

#include <torch/torch.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>

#include "agents/actor_critic/sac.hpp"
#include "agents/actor_critic/td3.hpp"
#include "agents/policy_gradient/reinforce.hpp"
#include "agents/policy_gradient/rollout_agent.hpp"
#include "agents/value_based/dqn.hpp"
#include "rl/normalize.hpp"
#include "rl/trainee.hpp"
#include "rl/vector_env.hpp"

namespace rl {

/// Makes one fresh env (the registry's make_env, with the run's keywords).
template <class Act>
using EnvMaker = std::function<std::unique_ptr<Env<Eigen::VectorXf, Act>>()>;

/// Keeps the best parameters a greedy check has seen, for any agent with
/// parameters_snapshot() / restore_parameters().
class BestParameters {
 public:
  void keep(torch::Tensor snapshot) { best_ = std::move(snapshot); }
  template <class Agent>
  void restore_into(Agent& agent) const {
    if (best_.defined()) agent.restore_parameters(best_);
  }
  void save(const std::filesystem::path& dir) const;
  void load(const std::filesystem::path& dir);

 private:
  torch::Tensor best_;
};

/// What every adapter shares: the agent and its training envs, the env maker
/// for checks and evaluation, the best parameters, and the calls that pass
/// straight through to the agent.
template <class Agent, class Act>
class AgentTrainee : public Trainee {
 public:
  void begin(std::uint64_t seed) override { agent_.begin(envs_, seed); }
  std::int64_t env_steps() const override { return agent_.env_steps(); }
  std::int64_t updates() const override { return agent_.updates(); }
  void keep_best() override { best_.keep(agent_.parameters_snapshot()); }
  void restore_best() override { best_.restore_into(agent_); }
  void save_best(const std::filesystem::path& dir) const override { best_.save(dir); }
  void load_best(const std::filesystem::path& dir) override { best_.load(dir); }
  void save_checkpoint(const std::filesystem::path& dir,
                       const std::function<void(const std::filesystem::path&)>& extra) override {
    agent_.save_checkpoint(dir, envs_, extra);
  }
  void load_checkpoint(const std::filesystem::path& dir) override {
    agent_.load_checkpoint(dir, envs_);
  }
  /// Greedy checks and the evaluation of the saved policy play envs from
  /// `make` instead of the training envs' maker: a validation period that
  /// training never sees, so the best-checked policy is selected on it.
  void evaluate_on(EnvMaker<Act> make) {
    evaluation_env_ = std::move(make);
    check_envs_.reset();
  }

 protected:
  AgentTrainee(Agent& agent, EnvMaker<Act> make_env, VectorEnv<Act> envs)
      : agent_(agent), make_env_(std::move(make_env)), envs_(std::move(envs)) {}
  /// `episodes` envs for a greedy check, made again when the count changes.
  VectorEnv<Act>& check_envs(int episodes);
  /// One env for evaluating a policy: evaluate_on()'s, else the training one's.
  std::unique_ptr<Env<Eigen::VectorXf, Act>> make_evaluation_env() const {
    return evaluation_env_ ? evaluation_env_() : make_env_();
  }

  Agent& agent_;
  EnvMaker<Act> make_env_;
  EnvMaker<Act> evaluation_env_;  ///< empty: make_env_
  VectorEnv<Act> envs_;
  std::optional<VectorEnv<Act>> check_envs_;
  BestParameters best_;
};

class DqnTrainee : public AgentTrainee<Dqn, int> {
 public:
  DqnTrainee(Dqn& agent, EnvMaker<int> make_env, int num_envs);

  void advance() override { agent_.step(envs_); }
  const std::vector<EpisodeRecord>& finished_episodes() const override {
    return envs_.finished_episodes();
  }
  std::int64_t budget() const override { return agent_.config().total_steps; }
  std::int64_t budget_used() const override { return agent_.env_steps(); }
  std::string budget_unit() const override { return "steps"; }
  std::vector<Metric> metrics() const override;
  bool updates_finite() const override {
    return std::isfinite(agent_.last_loss()) && std::isfinite(agent_.last_mean_q());
  }
  bool checks_each_episode() const override { return true; }
  Evaluation greedy_check(int episodes, std::uint64_t seed) override;
  void export_policy(const std::filesystem::path& path) override { agent_.export_policy(path); }
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override;
  /// Q-values beyond the largest possible return.
  void diagnose(Diagnostics& diagnostics, const RunFacts& facts) const override;
  /// value_based_rules(), with this agent's settings.
  DiagnosticRules diagnostic_rules() const override;
};

/// SAC or TD3 (and DDPG, a TD3) on Box actions; checks and the evaluation play
/// the deterministic policy.
template <class Agent>
class ActorCriticTrainee : public AgentTrainee<Agent, Eigen::VectorXf> {
 public:
  ActorCriticTrainee(Agent& agent, EnvMaker<Eigen::VectorXf> make_env, int num_envs);

  void advance() override { this->agent_.step(this->envs_); }
  const std::vector<EpisodeRecord>& finished_episodes() const override {
    return this->envs_.finished_episodes();
  }
  std::int64_t budget() const override { return this->agent_.config().total_steps; }
  std::int64_t budget_used() const override { return this->agent_.env_steps(); }
  std::string budget_unit() const override { return "steps"; }
  std::vector<Metric> metrics() const override;
  bool updates_finite() const override {
    const auto& s = this->agent_.last_stats();
    return std::isfinite(s.critic_loss) && std::isfinite(s.actor_loss) && std::isfinite(s.mean_q);
  }
  DiagnosticRules diagnostic_rules() const override { return actor_critic_rules(); }
  bool checks_each_episode() const override { return true; }
  Evaluation greedy_check(int episodes, std::uint64_t seed) override;
  void export_policy(const std::filesystem::path& path) override {
    this->agent_.export_policy(path);
  }
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override;
};

/// A2C, PPO (Agent = RolloutAgent) or REINFORCE (Agent = Reinforce), on
/// Discrete (Act = int) or Box (Act = Eigen::VectorXf) actions. With
/// `normalize_observation` the training envs normalise observations with
/// running statistics shared by all of them; checks see raw observations
/// normalised with the statistics so far, and the exported policy carries them.
template <class Act, class Agent>
class PolicyGradientTrainee : public AgentTrainee<Agent, Act> {
 public:
  PolicyGradientTrainee(Agent& agent, EnvMaker<Act> make_env, int num_envs,
                        bool normalize_observation);

  void advance() override {
    this->agent_.collect(this->envs_);
    this->agent_.learn();
  }
  const std::vector<EpisodeRecord>& finished_episodes() const override {
    return this->agent_.finished_episodes();
  }
  std::int64_t budget() const override;
  std::int64_t budget_used() const override;
  std::string budget_unit() const override;
  /// policy_gradient_rules(), with this agent's settings.
  DiagnosticRules diagnostic_rules() const override;
  std::vector<Metric> metrics() const override;
  bool updates_finite() const override {
    const auto& s = this->agent_.last_stats();
    return std::isfinite(s.policy_loss) && std::isfinite(s.value_loss) &&
           std::isfinite(s.entropy) && std::isfinite(s.approx_kl);
  }
  Evaluation greedy_check(int episodes, std::uint64_t seed) override;
  void export_policy(const std::filesystem::path& path) override;
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override;
  nlohmann::json state() const override;
  void load_state(const nlohmann::json& state) override;

 private:
  PolicyGradientTrainee(Agent& agent, EnvMaker<Act> make_env, int num_envs,
                        std::shared_ptr<NormalizerStats> stats);
  /// Raw observations as the policy was trained on them.
  torch::Tensor policy_input(const typename VectorEnv<Act>::Observations& observations) const;

  std::shared_ptr<NormalizerStats> observation_stats_;  ///< null unless normalising
};

}  // namespace rl
