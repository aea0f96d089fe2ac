// PPO: the clipped objective on a hand-made batch, exported policies, and short
// learning runs on CartPole (discrete) and LunarLander (continuous).
#include "agents/ppo.hpp"

#include <gtest/gtest.h>
#include <torch/script.h>

#include "agents/policy_export.hpp"
#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

// Exposes the loss hook and the network for a hand-made batch.
class InspectablePpo : public Ppo {
 public:
  using Ppo::compute_loss;
  using Ppo::Ppo;
};

TEST(Ppo, ClippedSurrogateOnAHandMadeBatch) {
  PpoConfig config;
  config.clip_range = 0.2;
  config.vf_coef = 0.0;
  config.ent_coef = 0.0;
  config.normalize_advantage = false;
  InspectablePpo agent(4, Discrete(2), config, 3);
  RolloutBatch batch;
  batch.observations = torch::randn({4, 4});
  batch.actions = torch::tensor({0, 1, 0, 1}, torch::kLong);
  const auto now = agent.network()->evaluate(batch.observations, batch.actions).log_prob.detach();
  // Old log-probabilities chosen so that the ratios are 0.5, 1.0, 1.5, 1.1.
  const auto ratios = torch::tensor({0.5f, 1.0f, 1.5f, 1.1f});
  batch.log_probs = now - torch::log(ratios);
  batch.advantages = torch::tensor({1.0f, -1.0f, 1.0f, -1.0f});
  batch.values = torch::zeros({4});
  batch.returns = torch::zeros({4});
  PpoStats stats;
  const double loss = agent.compute_loss(batch, stats).item<double>();
  // min(r A, clip(r, 0.8, 1.2) A): 0.5, -1.0, 1.2, -1.1; the loss is minus their mean.
  EXPECT_NEAR(loss, -(0.5 - 1.0 + 1.2 - 1.1) / 4, 1e-5);
  EXPECT_NEAR(stats.clip_fraction, 0.5, 1e-6) << "0.5 and 1.5 are outside [0.8, 1.2]";

  config.clip_range = 0.0;  // plain policy gradient: -mean(r A)
  InspectablePpo unclipped(4, Discrete(2), config, 3);
  const auto now2 =
      unclipped.network()->evaluate(batch.observations, batch.actions).log_prob.detach();
  batch.log_probs = now2 - torch::log(ratios);
  EXPECT_NEAR(unclipped.compute_loss(batch, stats).item<double>(), -(0.5 - 1.0 + 1.5 - 1.1) / 4,
              1e-5);
}

TEST(Ppo, RejectsAVectorEnvThatResetsOnTheNextStep) {
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kNextStep);
  Ppo agent(4, env.single_action_space(), PpoConfig{}, 0);
  EXPECT_THROW(agent.begin(env, 0), std::invalid_argument);
}

class PolicyExport : public ::testing::TestWithParam<bool> {};

TEST_P(PolicyExport, ReloadedPolicyActsLikeTheLiveNetwork) {
  const bool continuous = GetParam();
  const Space space =
      continuous ? Space(Box(Eigen::VectorXf::Constant(2, -1.f), Eigen::VectorXf::Constant(2, 1.f)))
                 : Space(Discrete(3));
  PpoConfig config;
  config.hidden = {16, 8};
  Ppo agent(5, space, config, 11);
  const auto path = testing::scratch_path("ppo_test", continuous ? "gauss.pt" : "categorical.pt");
  Eigen::VectorXf low = Eigen::VectorXf::Constant(2, -1.f), high = -low;
  save_actor_critic_policy(agent.network(), path, low, high);
  auto loaded = torch::jit::load(path.string());
  torch::manual_seed(5);
  const auto obs = torch::randn({64, 5}) * 3;
  torch::NoGradGuard no_grad;
  const auto file_actions = loaded.forward({obs}).toTensor();
  auto live = agent.act_deterministic(obs);
  if (continuous) live = live.clamp(-1, 1);
  EXPECT_TRUE(torch::equal(file_actions, live));
  const auto file_values = loaded.get_method("value")({obs}).toTensor();
  EXPECT_TRUE(torch::allclose(file_values, agent.network()->value(obs)));
}
INSTANTIATE_TEST_SUITE_P(DiscreteAndContinuous, PolicyExport, ::testing::Bool());

// Trains with `config` for its total_steps and returns the deterministic
// policy's mean return over `episodes` evaluation episodes.
template <class Act>
double train_and_evaluate(const std::string& id, const Kwargs& kwargs, const PpoConfig& config,
                          int num_envs, std::uint64_t seed, int episodes) {
  auto env = make_vector_env<Act>(id, kwargs, num_envs, AutoReset::kSameStep);
  Ppo agent(env.observation_size(), env.single_action_space(), config, seed);
  agent.begin(env, seed);
  while (agent.env_steps() < config.total_steps) {
    agent.collect(env);
    agent.learn();
  }
  auto eval_env = make_env<Eigen::VectorXf, Act>(id, kwargs);
  const auto result = evaluate<Eigen::VectorXf,
                               Act>(*eval_env, episodes, 1000, [&](const Eigen::VectorXf& obs) {
    const auto out =
        agent.act_deterministic(torch::from_blob(const_cast<float*>(obs.data()), {1, obs.size()}));
    if constexpr (std::is_same_v<Act, int>) {
      return static_cast<int>(out[0].item<std::int64_t>());
    } else {
      return Eigen::VectorXf(
          Eigen::Map<const Eigen::VectorXf>(out.data_ptr<float>(), 2).cwiseMax(-1.f).cwiseMin(1.f));
    }
  });
  return mean_std(result.returns).mean;
}

TEST(PpoLearning, SolvesCartPoleWithAFixedSeed) {
  PpoConfig config;  // the RL Zoo's CartPole settings, over a shorter run
  config.n_steps = 32;
  config.total_steps = 40960;
  config.gamma = 0.98;
  config.gae_lambda = 0.8;
  config.learning_rate = 1e-3;
  config.learning_rate_end = 0.0;
  config.n_epochs = 20;
  config.batch_size = 256;
  EXPECT_GE(train_and_evaluate<int>("CartPole-v1", {}, config, 8, 1, 10), 475.0);
}

TEST(PpoLearning, ContinuousLunarLanderImprovesOnARandomStart) {
  // Untrained, the Gaussian mean is near 0: main engine at half throttle or off,
  // side engines off; it crashes at about -230 on these seeds. 80k steps must
  // do clearly better (about -130 here; solving takes a million).
  PpoConfig config;
  config.n_steps = 256;
  config.total_steps = 81920;
  config.gamma = 0.99;
  config.gae_lambda = 0.95;
  config.n_epochs = 4;
  config.batch_size = 256;
  config.ent_coef = 0.0;
  const Kwargs continuous{{"continuous", "true"}};
  PpoConfig untrained = config;
  untrained.total_steps = 1;
  const double before =
      train_and_evaluate<Eigen::VectorXf>("LunarLander-v3", continuous, untrained, 16, 4, 10);
  const double after =
      train_and_evaluate<Eigen::VectorXf>("LunarLander-v3", continuous, config, 16, 4, 10);
  EXPECT_GT(after, before + 50) << "before " << before << ", after " << after;
}

}  // namespace
}  // namespace rl
