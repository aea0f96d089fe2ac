#include "agents/training/trainees.hpp"

#include <fmt/format.h>
#include <torch/script.h>

#include <cmath>
#include <sstream>

#include "rl/torch_files.hpp"
#include "rl/torchscript_policy.hpp"

namespace rl {
namespace {

template <class Act>
VectorEnv<Act> vector_of(const EnvMaker<Act>& make_env, int num_envs, AutoReset mode,
                         const std::shared_ptr<NormalizerStats>& stats = nullptr) {
  if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, Act>>> envs;
  for (int i = 0; i < num_envs; ++i) {
    auto env = make_env();
    if (stats) env = std::make_unique<NormalizeObservation<Act>>(std::move(env), stats);
    envs.push_back(std::move(env));
  }
  return VectorEnv<Act>(std::move(envs), mode);
}

template <class Matrix>
torch::Tensor tensor_of(const Matrix& observations) {
  return torch::from_blob(const_cast<float*>(observations.data()),
                          {observations.rows(), observations.cols()});
}

}  // namespace

void BestParameters::save(const std::filesystem::path& dir) const {
  if (best_.defined()) save_value(best_, dir / "best.pt");
}

void BestParameters::load(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "best.pt")) load_value(best_, dir / "best.pt");
}

template <class Agent, class Act>
VectorEnv<Act>& AgentTrainee<Agent, Act>::check_envs(int episodes) {
  if (!check_envs_ || check_envs_->num_envs() != episodes) {
    check_envs_.emplace(
        vector_of(evaluation_env_ ? evaluation_env_ : make_env_, episodes, AutoReset::kNextStep));
  }
  return *check_envs_;
}

// --- DQN -----------------------------------------------------------------------

DqnTrainee::DqnTrainee(Dqn& agent, EnvMaker<int> make_env, int num_envs)
    : AgentTrainee(agent, make_env, vector_of(make_env, num_envs, AutoReset::kSameStep)) {}

std::vector<Metric> DqnTrainee::metrics() const {
  return {{"epsilon", "charts/epsilon", agent_.epsilon()},
          {"loss", "losses/td_loss", agent_.last_loss()},
          {"mean_q", "losses/q_values", agent_.last_mean_q()}};
}

Evaluation DqnTrainee::greedy_check(int episodes, std::uint64_t seed) {
  return evaluate_batched<int>(
      this->check_envs(episodes), seed,
      [&](const VectorEnv<int>::Observations& obs) { return agent_.greedy(tensor_of(obs)); });
}

Evaluation DqnTrainee::evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                            std::uint64_t seed) {
  const auto env = filmed(make_evaluation_env());
  const int obs_size = agent_.observation_size();
  TorchScriptPolicy policy(path, obs_size, agent_.num_actions());
  return evaluate<Eigen::VectorXf, int>(*env, episodes, seed, [&](const Eigen::VectorXf& obs) {
    return policy.act(torch::from_blob(const_cast<float*>(obs.data()), {1, obs_size}))[0];
  });
}

void DqnTrainee::diagnose(Diagnostics& d, const RunFacts& facts) const {
  if (!facts.trained) return;  // the live agent was not the one evaluated
  // Rewards of at most 1 per step (CartPole's) bound the discounted return by
  // the episode length; above twice that, the Q-values are diverging.
  const double max_return = make_env_()->max_episode_steps().value_or(500);
  if (std::abs(agent_.last_mean_q()) > 2.0 * max_return) {
    d.warn("q_divergence", fmt::format("mean Q of the last minibatch is {:.1f}, above the largest "
                                       "possible discounted return ({:.1f}): the Q-values are "
                                       "diverging. Lower learning_rate or update the target less "
                                       "often.",
                                       agent_.last_mean_q(), max_return));
  }
}

DiagnosticRules DqnTrainee::diagnostic_rules() const {
  const DqnConfig& c = agent_.config();
  ValueBasedSettings settings;
  settings.epsilon_floor = c.epsilon.end;
  settings.epsilon_explores = !c.noisy;
  settings.buffer_size = c.buffer_size;
  settings.learning_starts = c.learning_starts;
  settings.batch_size = c.batch_size;
  settings.target_update_interval = c.target_update_interval;
  settings.tau = c.tau;
  settings.train_freq = c.train_freq;
  settings.episode_limit = make_env_()->max_episode_steps().value_or(0);
  return value_based_rules(settings);
}

// --- SAC, TD3 -------------------------------------------------------------------

template <class Agent>
ActorCriticTrainee<Agent>::ActorCriticTrainee(Agent& agent, EnvMaker<Eigen::VectorXf> make_env,
                                              int num_envs)
    : AgentTrainee<Agent, Eigen::VectorXf>(agent, make_env,
                                           vector_of(make_env, num_envs, AutoReset::kSameStep)) {}

template <>
std::vector<Metric> ActorCriticTrainee<Sac>::metrics() const {
  const SacStats& s = agent_.last_stats();
  // The temperature as it stands, not as the last update used it: before the
  // first update there is no last update, and a logged 0 would read as a
  // temperature that collapsed.
  return {{"critic_loss", "losses/qf_loss", s.critic_loss},
          {"actor_loss", "losses/actor_loss", s.actor_loss},
          {"ent_coef", "losses/alpha", agent_.ent_coef()},
          {"entropy", "losses/entropy", s.entropy},
          {"mean_q", "losses/qf_values", s.mean_q},
          {"saturation", "charts/action_saturation", s.saturation}};
}

template <>
std::vector<Metric> ActorCriticTrainee<Td3>::metrics() const {
  const Td3Stats& s = agent_.last_stats();
  return {{"critic_loss", "losses/qf_loss", s.critic_loss},
          {"actor_loss", "losses/actor_loss", s.actor_loss},
          {"mean_q", "losses/qf1_values", s.mean_q},
          {"saturation", "charts/action_saturation", s.saturation}};
}

template <class Agent>
Evaluation ActorCriticTrainee<Agent>::greedy_check(int episodes, std::uint64_t seed) {
  return evaluate_batched<Eigen::VectorXf>(
      this->check_envs(episodes), seed, [&](const VectorEnv<Eigen::VectorXf>::Observations& obs) {
        return this->agent_.act_deterministic(tensor_of(obs));
      });
}

template <class Agent>
Evaluation ActorCriticTrainee<Agent>::evaluate_policy_file(const std::filesystem::path& path,
                                                           int episodes, std::uint64_t seed) {
  const auto env = this->filmed(this->make_evaluation_env());
  auto policy = load_module(path);
  const int obs_size = this->agent_.observation_size();
  return evaluate<Eigen::VectorXf, Eigen::VectorXf>(
      *env, episodes, seed, [&](const Eigen::VectorXf& obs) -> Eigen::VectorXf {
        torch::NoGradGuard no_grad;
        const auto input = torch::from_blob(const_cast<float*>(obs.data()), {1, obs_size});
        const auto action = policy.forward({input}).toTensor().contiguous();
        return Eigen::Map<const Eigen::VectorXf>(action.data_ptr<float>(), action.size(1));
      });
}

template class ActorCriticTrainee<Sac>;
template class ActorCriticTrainee<Td3>;

// --- A2C, PPO, REINFORCE -----------------------------------------------------

template <class Act, class Agent>
PolicyGradientTrainee<Act, Agent>::PolicyGradientTrainee(Agent& agent, EnvMaker<Act> make_env,
                                                         int num_envs, bool normalize_observation)
    : PolicyGradientTrainee(agent, std::move(make_env), num_envs,
                            normalize_observation
                                ? std::make_shared<NormalizerStats>(agent.observation_size())
                                : nullptr) {}

template <class Act, class Agent>
PolicyGradientTrainee<Act, Agent>::PolicyGradientTrainee(Agent& agent, EnvMaker<Act> make_env,
                                                         int num_envs,
                                                         std::shared_ptr<NormalizerStats> stats)
    : AgentTrainee<Agent, Act>(agent, make_env,
                               vector_of(make_env, num_envs, AutoReset::kSameStep, stats)),
      observation_stats_(std::move(stats)) {}

namespace {
std::int64_t budget_of(const RolloutAgent& agent) { return agent.rollout_config().total_steps; }
std::int64_t budget_of(const Reinforce& agent) { return agent.config().max_episodes; }
std::int64_t used_of(const RolloutAgent& agent) { return agent.env_steps(); }
std::int64_t used_of(const Reinforce& agent) { return agent.episodes(); }
double max_grad_norm_of(const RolloutAgent& agent) { return agent.rollout_config().max_grad_norm; }
double max_grad_norm_of(const Reinforce& agent) { return agent.config().max_grad_norm; }
}  // namespace

template <class Act, class Agent>
std::int64_t PolicyGradientTrainee<Act, Agent>::budget() const {
  return budget_of(this->agent_);
}

template <class Act, class Agent>
std::int64_t PolicyGradientTrainee<Act, Agent>::budget_used() const {
  return used_of(this->agent_);
}

template <class Act, class Agent>
std::string PolicyGradientTrainee<Act, Agent>::budget_unit() const {
  return std::is_same_v<Agent, Reinforce> ? "episodes" : "steps";
}

template <class Act, class Agent>
DiagnosticRules PolicyGradientTrainee<Act, Agent>::diagnostic_rules() const {
  return policy_gradient_rules({max_grad_norm_of(this->agent_)});
}

template <class Act, class Agent>
std::vector<Metric> PolicyGradientTrainee<Act, Agent>::metrics() const {
  const UpdateStats& s = this->agent_.last_stats();
  return {{"policy_loss", "losses/policy_loss", s.policy_loss},
          {"value_loss", "losses/value_loss", s.value_loss},
          {"entropy", "losses/entropy", s.entropy},
          {"approx_kl", "losses/approx_kl", s.approx_kl},
          {"clip_fraction", "losses/clipfrac", s.clip_fraction},
          {"explained_variance", "losses/explained_variance", s.explained_variance},
          {"grad_norm", "losses/grad_norm", s.grad_norm},
          {"grad_clipped", "losses/grad_clipped", s.grad_clipped},
          {"learning_rate", "charts/learning_rate", s.learning_rate}};
}

template <class Act, class Agent>
torch::Tensor PolicyGradientTrainee<Act, Agent>::policy_input(
    const typename VectorEnv<Act>::Observations& observations) const {
  auto input = tensor_of(observations);
  if (!observation_stats_) return input;
  const auto& s = observation_stats_->stats;
  const auto size = static_cast<std::int64_t>(s.mean().size());
  const auto mean = torch::from_blob(const_cast<double*>(s.mean().data()), {size}, torch::kFloat64);
  const auto var =
      torch::from_blob(const_cast<double*>(s.variance().data()), {size}, torch::kFloat64);
  return ((input - mean.to(torch::kFloat32)) / torch::sqrt(var.to(torch::kFloat32) + 1e-8f))
      .contiguous();
}

template <class Act, class Agent>
Evaluation PolicyGradientTrainee<Act, Agent>::greedy_check(int episodes, std::uint64_t seed) {
  const auto& actions = this->agent_.actions();
  return evaluate_batched<Act>(
      this->check_envs(episodes), seed, [&](const typename VectorEnv<Act>::Observations& obs) {
        return to_env_actions<Act>(this->agent_.act_deterministic(policy_input(obs)), actions.low,
                                   actions.high);
      });
}

template <class Act, class Agent>
void PolicyGradientTrainee<Act, Agent>::export_policy(const std::filesystem::path& path) {
  PolicyExportOptions options{this->agent_.actions().low, this->agent_.actions().high, {}, {}};
  if (observation_stats_) {
    options.observation_mean = observation_stats_->stats.mean().template cast<float>();
    options.observation_variance = observation_stats_->stats.variance().template cast<float>();
  }
  this->agent_.export_policy(path, options);
}

template <class Act, class Agent>
Evaluation PolicyGradientTrainee<Act, Agent>::evaluate_policy_file(
    const std::filesystem::path& path, int episodes, std::uint64_t seed) {
  const auto env = this->filmed(this->make_evaluation_env());
  auto policy = load_module(path);
  const auto& actions = this->agent_.actions();
  const int obs_size = this->agent_.observation_size();
  return evaluate<Eigen::VectorXf, Act>(*env, episodes, seed, [&](const Eigen::VectorXf& obs) {
    torch::NoGradGuard no_grad;
    const auto input = torch::from_blob(const_cast<float*>(obs.data()), {1, obs_size});
    return to_env_actions<Act>(policy.forward({input}).toTensor(), actions.low, actions.high)[0];
  });
}

template <class Act, class Agent>
nlohmann::json PolicyGradientTrainee<Act, Agent>::state() const {
  nlohmann::json state = nlohmann::json::object();
  if (observation_stats_) {
    std::ostringstream stats;
    observation_stats_->stats.save(stats);
    state["observation_stats"] = stats.str();
  }
  return state;
}

template <class Act, class Agent>
void PolicyGradientTrainee<Act, Agent>::load_state(const nlohmann::json& state) {
  if (!observation_stats_) return;
  if (!state.contains("observation_stats")) {
    throw std::runtime_error("the checkpoint has no observation statistics");
  }
  std::istringstream stats(state.at("observation_stats").get<std::string>());
  observation_stats_->stats.load(stats);
  if (!stats) throw std::runtime_error("the checkpoint's observation statistics are malformed");
}

template class PolicyGradientTrainee<int, RolloutAgent>;
template class PolicyGradientTrainee<Eigen::VectorXf, RolloutAgent>;
template class PolicyGradientTrainee<int, Reinforce>;
template class PolicyGradientTrainee<Eigen::VectorXf, Reinforce>;

}  // namespace rl
