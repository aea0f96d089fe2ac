#pragma once
// The cooperative learners (agents/multi_agent/: TeamQ's IQL, VDN and QMIX;
// MAPPO and IPPO) as a Trainee: one advance() is the agent's own unit (a
// vector step, or a rollout and its update); returns are the team's (the sum
// of the agents' rewards); checks play one episode per env side by side,
// each agent acting on its valid actions as the agent's evaluation() says
// (its best one, or one sampled from its policy, drawn from a generator the
// check's seed fixes); the policy file is the team's TorchScript policy
// (agents/multi_agent/team_policy.hpp), evaluated with action masks in the
// same way, so that it scores what the live agent scores.
//
// An Agent has begin(envs, seed), advance(envs), finished_episodes(),
// env_steps(), updates(), budget(), metrics(), initial_memory(rows) and
// scores(observations, memory) (a policy with memory carries it from step to
// step; one without leaves it undefined), evaluation(), parameters_snapshot(),
// restore_parameters(), export_policy(path), save_checkpoint(dir, envs, extra),
// load_checkpoint(dir, envs), and kChecksEachEpisode (whether its policy
// changes within an advance()).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>

#include "agents/multi_agent/team_policy.hpp"
#include "agents/training/trainees.hpp"
#include "rl/multi_agent_evaluation.hpp"
#include "rl/torchscript_policy.hpp"
#include "rl/trainee.hpp"

namespace rl {

using MultiAgentEnvMaker = std::function<std::unique_ptr<MultiAgentEnv>()>;

/// `count` envs from `make`.
MultiAgentVectorEnv multi_agent_vector_of(const MultiAgentEnvMaker& make, int count,
                                          AutoReset mode);

/// How a team's policy file acts under `evaluation`: the deterministic policy
/// is the file's own forward(obs, masks); otherwise team_actions() on its
/// scores, drawing from `rng`. A policy with memory carries `memory` (its
/// initial_memory() of every row) from step to step. The references must
/// outlive the actor.
TeamAct policy_file_actor(TorchScriptPolicy& policy, const TeamEvaluation& evaluation, Rng& rng,
                          torch::Tensor& memory);

template <class Agent>
class TeamTrainee : public Trainee {
 public:
  TeamTrainee(Agent& agent, MultiAgentEnvMaker make_env, int num_envs)
      : agent_(agent),
        make_env_(std::move(make_env)),
        envs_(multi_agent_vector_of(make_env_, num_envs, AutoReset::kSameStep)) {}

  void begin(std::uint64_t seed) override { agent_.begin(envs_, seed); }
  void advance() override { agent_.advance(envs_); }
  const std::vector<EpisodeRecord>& finished_episodes() const override {
    return agent_.finished_episodes();
  }
  std::int64_t env_steps() const override { return agent_.env_steps(); }
  std::int64_t updates() const override { return agent_.updates(); }
  std::int64_t budget() const override { return agent_.config().total_steps; }
  std::int64_t budget_used() const override { return agent_.env_steps(); }
  std::string budget_unit() const override { return "steps"; }
  std::vector<Metric> metrics() const override { return agent_.metrics(); }
  /// The team agents' metrics are their last update's numbers (a few losses and
  /// statistics), cheap enough to look at after every advance().
  bool updates_finite() const override {
    for (const Metric& metric : agent_.metrics()) {
      if (!std::isfinite(metric.value)) return false;
    }
    return true;
  }
  bool checks_each_episode() const override { return Agent::kChecksEachEpisode; }

  Evaluation greedy_check(int episodes, std::uint64_t seed) override {
    Rng rng(derive_seed(seed, "evaluation actions"));
    auto& envs = envs_of(check_envs_, episodes);
    // Every env starts its episode together, so the memory starts once.
    torch::Tensor memory = agent_.initial_memory(envs.num_envs() * envs.num_agents());
    return evaluate_team_batched(envs, seed,
                                 [&](const MultiAgentEnv::Observations& observations,
                                     const MultiAgentEnv::ActionMasks& masks) {
                                   return team_actions(agent_.scores(observations, memory), masks,
                                                       agent_.evaluation(), rng);
                                 });
  }
  void keep_best() override { best_.keep(agent_.parameters_snapshot()); }
  void restore_best() override { best_.restore_into(agent_); }
  void save_best(const std::filesystem::path& dir) const override { best_.save(dir); }
  void load_best(const std::filesystem::path& dir) override { best_.load(dir); }

  void export_policy(const std::filesystem::path& path) override { agent_.export_policy(path); }
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t seed) override {
    const auto& probe = envs_.env(0);
    TorchScriptPolicy policy(path, probe.observation_space().size(), probe.action_space().n,
                             probe.num_agents());
    Rng rng(derive_seed(seed, "evaluation actions"));
    auto& envs = envs_of(evaluation_envs_, episodes);
    torch::Tensor memory = policy.initial_memory(envs.num_envs() * envs.num_agents());
    return evaluate_team_batched(envs, seed,
                                 policy_file_actor(policy, agent_.evaluation(), rng, memory));
  }

  void save_checkpoint(const std::filesystem::path& dir,
                       const std::function<void(const std::filesystem::path&)>& extra) override {
    agent_.save_checkpoint(dir, envs_, extra);
  }
  void load_checkpoint(const std::filesystem::path& dir) override {
    agent_.load_checkpoint(dir, envs_);
  }
  /// A loss or statistic that became NaN or infinite; values (a mean_q
  /// metric) far above every return seen.
  void diagnose(Diagnostics& diagnostics, const RunFacts& facts) const override {
    if (!facts.trained) return;  // the live agent was not the one evaluated
    for (const Metric& metric : agent_.metrics()) {
      if (!std::isfinite(metric.value)) {
        diagnostics.warn("nan", metric.column +
                                    " became NaN or infinite: lower the learning rate, or clip "
                                    "gradients harder (max_grad_norm).");
        return;
      }
      const double seen =
          std::max({1.0, std::abs(facts.eval_mean_return), std::abs(facts.train_recent_mean)});
      if (metric.column == "mean_q" && std::abs(metric.value) > 10 * seen) {
        diagnostics.warn(
            "q_divergence",
            fmt::format("the mean value of the last minibatch is {:.1f}, more than ten times any "
                        "return seen ({:.2f}): overestimation is feeding on itself. Lower gamma "
                        "(the growth scales with 1 / (1 - gamma)), learning_rate or tau.",
                        metric.value, seen));
      }
    }
  }

 private:
  MultiAgentVectorEnv& envs_of(std::optional<MultiAgentVectorEnv>& slot, int count) {
    if (!slot || slot->num_envs() != count) {
      slot.emplace(multi_agent_vector_of(make_env_, count, AutoReset::kNextStep));
    }
    return *slot;
  }

  Agent& agent_;
  MultiAgentEnvMaker make_env_;
  MultiAgentVectorEnv envs_;
  std::optional<MultiAgentVectorEnv> check_envs_, evaluation_envs_;
  BestParameters best_;
};

}  // namespace rl
