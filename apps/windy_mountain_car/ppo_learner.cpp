#include "apps/windy_mountain_car/ppo_learner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <vector>

#include "agents/policy_gradient/policy_export.hpp"
#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/normalize.hpp"
#include "rl/random.hpp"
#include "rl/vector_env.hpp"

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

void LearnedPpo::save(const std::filesystem::path& path) const {
  write_via_temporary(
      path, [&](const std::filesystem::path& temporary) { policy_.save(temporary.string()); });
}

std::pair<LearnedPpo, std::int64_t> train_ppo(const PpoLearnerConfig& config,
                                              const std::string& env_id, const Kwargs& kwargs,
                                              std::uint64_t seed,
                                              const EpisodeCallback& on_episode) {
  const auto probe = make_env<Eigen::VectorXf, int>(env_id, kwargs);
  const int obs_size = std::get<Box>(probe->observation_space()).size();
  auto stats = std::make_shared<NormalizerStats>(obs_size);
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, int>>> envs;
  for (int i = 0; i < config.num_envs; ++i) {
    envs.push_back(std::make_unique<NormalizeObservation<int>>(
        make_env<Eigen::VectorXf, int>(env_id, kwargs), stats));
  }
  VectorEnv<int> env(std::move(envs), AutoReset::kSameStep);
  Ppo agent(obs_size, env.single_action_space(), config.agent, seed);
  agent.begin(env, derive_seed(seed, "env"));
  const auto start = std::chrono::steady_clock::now();
  while (agent.env_steps() < config.agent.total_steps) {
    agent.collect(env);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& episode : agent.finished_episodes()) {
      on_episode(episode, agent.env_steps(), seconds);
    }
    agent.learn();
  }
  PolicyExportOptions options;
  options.observation_mean = stats->stats.mean().cast<float>();
  options.observation_variance = stats->stats.variance().cast<float>();
  return {LearnedPpo(export_actor_critic_policy(agent.network(), options)), agent.env_steps()};
}

}  // namespace rl::app
