// PPO: the clipped objective on a hand-made batch, exported policies, and short
// learning runs on CartPole (discrete) and LunarLander (continuous).
#include "agents/policy_gradient/ppo.hpp"

#include <gtest/gtest.h>
#include <torch/script.h>

#include "agents/policy_gradient/a2c.hpp"
#include "agents/policy_gradient/policy_export.hpp"
#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"
#include "tests/support/deterministic_return.hpp"
#include "tests/support/python_policy.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

// Exposes the loss hook and the network for a hand-made batch.
class InspectablePpo : public Ppo {
 public:
  using Ppo::compute_loss;
  using Ppo::Ppo;
};

TEST(Ppo_Unit, ClippedSurrogateOnAHandMadeBatch) {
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
  UpdateStats stats;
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

TEST(A2c_Unit, LossIsTheAdvantageWeightedLogLikelihoodPlusTheValueError) {
  A2cConfig config;
  config.vf_coef = 0.5;
  config.ent_coef = 0.1;
  A2c agent(4, Discrete(2), config, 3);
  RolloutBatch batch;
  batch.observations = torch::randn({3, 4});
  batch.actions = torch::tensor({0, 1, 1}, torch::kLong);
  batch.advantages = torch::tensor({2.0f, -1.0f, 0.5f});
  batch.returns = torch::tensor({1.0f, 0.0f, -1.0f});
  batch.log_probs = torch::zeros({3});  // A2C does not use them
  batch.values = torch::zeros({3});
  const auto now = agent.network()->evaluate(batch.observations, batch.actions);
  const double expected =
      (-(batch.advantages * now.log_prob).mean() + 0.5 * (now.value - batch.returns).pow(2).mean() -
       0.1 * now.entropy.mean())
          .item<double>();
  UpdateStats stats;
  EXPECT_NEAR(agent.compute_loss(batch, stats).item<double>(), expected, 1e-5);
}

// make_network() overridden with another MLP: that one is built, sampled,
// trained (through autograd: the subclass may have changed anything),
// checkpointed and exported.
class NarrowPpo : public Ppo {
 public:
  using Ppo::Ppo;
  ActorCritic make_network() const override {
    auto options = actor_critic_options(observation_size(), actions(), {8}, "relu", 0.0);
    return ActorCritic(options);
  }
};

TEST(Ppo_Unit, AnOverriddenNetworkIsTheOneTrainedCheckpointedAndExported) {
  PpoConfig config;
  config.n_steps = 16;
  config.batch_size = 32;
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  NarrowPpo agent(4, env.single_action_space(), config, 4);
  ASSERT_EQ(agent.network()->actor_layers().size(), 2u);
  EXPECT_EQ(agent.network()->actor_layers()[0]->weight.size(0), 8);
  EXPECT_FALSE(agent.uses_closed_form_gradient());
  agent.begin(env, 4);
  const auto before = agent.parameters_snapshot();
  agent.collect(env);
  agent.learn();
  EXPECT_FALSE(torch::equal(before, agent.parameters_snapshot()));
  const auto dir = testing::scratch_path("ppo_test", "narrow_checkpoint");
  agent.save_checkpoint(dir, env);
  NarrowPpo copy(4, env.single_action_space(), config, 77);
  auto env_copy = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  copy.load_checkpoint(dir, env_copy);
  EXPECT_TRUE(torch::equal(copy.parameters_snapshot(), agent.parameters_snapshot()));
  const auto path = testing::scratch_path("ppo_test", "narrow.pt");
  agent.export_policy(path);
  auto loaded = torch::jit::load(path.string());
  const auto obs = torch::randn({6, 4});
  EXPECT_TRUE(torch::equal(loaded.forward({obs}).toTensor(), agent.act_deterministic(obs)));
}

// A network class of its own, which prefers action 1 by a wide margin and counts
// its calls: collection samples through it, not through the closed form of the
// built-in MLP, and the built-in export refuses it.
class BiasedActorCriticImpl : public ActorCriticImpl {
 public:
  using ActorCriticImpl::ActorCriticImpl;
  torch::Tensor policy_output(const torch::Tensor& observations) override {
    ++calls;
    return ActorCriticImpl::policy_output(observations) + torch::tensor({0.0f, 50.0f});
  }
  int calls = 0;
};

class BiasedPpo : public Ppo {
 public:
  using Ppo::Ppo;
  ActorCritic make_network() const override {
    return ActorCritic(std::shared_ptr<ActorCriticImpl>(std::make_shared<BiasedActorCriticImpl>(
        actor_critic_options(observation_size(), actions(), {16}, "tanh", 0.0))));
  }
};

TEST(Ppo_Unit, CollectionSamplesThroughADerivedNetwork) {
  PpoConfig config;
  config.n_steps = 64;
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  BiasedPpo agent(4, env.single_action_space(), config, 2);
  agent.begin(env, 2);
  EXPECT_FALSE(agent.samples_in_closed_form());
  agent.collect(env);
  auto& network = dynamic_cast<BiasedActorCriticImpl&>(*agent.network());
  EXPECT_GE(network.calls, config.n_steps) << "one call per collected step at least";
  // Always pushing right, the pole falls within about ten steps (a random
  // policy's episodes last 22 on average, some far longer).
  ASSERT_FALSE(agent.finished_episodes().empty());
  for (const auto& episode : agent.finished_episodes()) EXPECT_LE(episode.length, 15);
  EXPECT_THROW(agent.export_policy(testing::scratch_path("ppo_test", "biased.pt")),
               std::logic_error);
}

TEST(Ppo_Unit, WeightsComeFromTheAgentsOwnGenerator) {
  const auto alone = Ppo(4, Discrete(2), PpoConfig{}, 1).parameters_snapshot();
  Ppo other(4, Discrete(2), PpoConfig{}, 2);
  other.parameters_snapshot();
  Ppo after(4, Discrete(2), PpoConfig{}, 1);
  EXPECT_TRUE(torch::equal(after.parameters_snapshot(), alone));
  EXPECT_FALSE(torch::equal(other.parameters_snapshot(), alone));
}

TEST(Ppo_Unit, RejectsAVectorEnvThatResetsOnTheNextStep) {
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kNextStep);
  Ppo agent(4, env.single_action_space(), PpoConfig{}, 0);
  EXPECT_THROW(agent.begin(env, 0), std::invalid_argument);
}

TEST(Ppo_Unit, ACheckpointContinuesExactly) {
  PpoConfig config;
  config.n_steps = 16;
  config.batch_size = 32;
  config.normalize_reward = true;  // its running statistics are part of the checkpoint
  auto env = make_vector_env<int>("CartPole-v1", {}, 4, AutoReset::kSameStep);
  Ppo agent(4, env.single_action_space(), config, 9);
  agent.begin(env, 9);
  for (int i = 0; i < 3; ++i) agent.collect(env), agent.learn();
  const auto dir = testing::scratch_path("ppo_test", "checkpoint");
  agent.save_checkpoint(dir, env);
  auto env_copy = make_vector_env<int>("CartPole-v1", {}, 4, AutoReset::kSameStep);
  Ppo copy(4, env_copy.single_action_space(), config, 123);  // another seed: all of it is loaded
  copy.load_checkpoint(dir, env_copy);
  EXPECT_TRUE(torch::equal(copy.parameters_snapshot(), agent.parameters_snapshot()));
  for (int i = 0; i < 2; ++i) {
    agent.collect(env), agent.learn();
    copy.collect(env_copy), copy.learn();
    EXPECT_EQ(copy.env_steps(), agent.env_steps());
    EXPECT_EQ(copy.last_stats().policy_loss, agent.last_stats().policy_loss) << i;
    EXPECT_EQ(copy.last_stats().value_loss, agent.last_stats().value_loss) << i;
  }
  EXPECT_TRUE(torch::equal(copy.parameters_snapshot(), agent.parameters_snapshot()));
}

class PolicyExport_Unit : public ::testing::TestWithParam<bool> {};

TEST_P(PolicyExport_Unit, ReloadedPolicyActsLikeTheLiveNetwork) {
  const bool continuous = GetParam();
  const Space space =
      continuous ? Space(Box(Eigen::VectorXf::Constant(2, -1.f), Eigen::VectorXf::Constant(2, 1.f)))
                 : Space(Discrete(3));
  PpoConfig config;
  config.hidden = {16, 8};
  Ppo agent(5, space, config, 11);
  const auto path = testing::scratch_path("ppo_test", continuous ? "gauss.pt" : "categorical.pt");
  Eigen::VectorXf low = Eigen::VectorXf::Constant(2, -1.f), high = -low;
  save_actor_critic_policy(agent.network(), path, {low, high, {}, {}});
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

  // Trained on normalised observations: the file takes raw ones and normalises them.
  Eigen::VectorXf mean(5), variance(5);
  mean << 1, -2, 0.5, 0, 3;
  variance << 4, 0.25, 1, 9, 2;
  const auto normalized_path =
      testing::scratch_path("ppo_test", continuous ? "gauss_norm.pt" : "categorical_norm.pt");
  save_actor_critic_policy(agent.network(), normalized_path, {low, high, mean, variance});
  auto normalizing = torch::jit::load(normalized_path.string());
  const auto mean_t = torch::from_blob(mean.data(), {5});
  const auto scale_t = torch::sqrt(torch::from_blob(variance.data(), {5}) + 1e-8);
  auto live_normalized = agent.act_deterministic((obs - mean_t) / scale_t);
  if (continuous) live_normalized = live_normalized.clamp(-1, 1);
  EXPECT_TRUE(torch::allclose(normalizing.forward({obs}).toTensor().to(torch::kFloat32),
                              live_normalized.to(torch::kFloat32), 1e-5, 1e-6));
  EXPECT_THROW(save_actor_critic_policy(agent.network(), normalized_path,
                                        {low, high, mean.head(3), variance}),
               std::invalid_argument);
}

TEST_P(PolicyExport_Unit, PythonLoadsThePolicyAndAgrees) {
  const bool continuous = GetParam();
  const Space space = continuous ? Space(Box(2, -1.f, 1.f)) : Space(Discrete(3));
  PpoConfig config;
  config.hidden = {16, 8};
  Ppo agent(5, space, config, 12);
  const auto path = testing::scratch_path("ppo_test", continuous ? "py_gauss.pt" : "py_cat.pt");
  Eigen::VectorXf low = Eigen::VectorXf::Constant(2, -1.f), high = -low;
  save_actor_critic_policy(agent.network(), path, {low, high, {}, {}});
  torch::manual_seed(6);
  const auto obs = torch::randn({32, 5}) * 3;
  const auto python = testing::python_forward(RL_SYSTEM_PYTHON, path, obs, path.parent_path());
  torch::NoGradGuard no_grad;
  auto live = agent.act_deterministic(obs);
  ASSERT_EQ(python.size(), 32u);
  if (!continuous) {
    EXPECT_EQ(python.get<std::vector<long>>(),
              std::vector<long>(live.data_ptr<std::int64_t>(), live.data_ptr<std::int64_t>() + 32));
  } else {
    live = live.clamp(-1, 1);
    for (int i = 0; i < 32; ++i) {
      for (int d = 0; d < 2; ++d) {
        EXPECT_NEAR(python[i][d].get<double>(), live[i][d].item<double>(), 1e-6) << i;
      }
    }
  }
}
INSTANTIATE_TEST_SUITE_P(DiscreteAndContinuous, PolicyExport_Unit, ::testing::Bool());

// Trains with `config` for its total_steps and returns the deterministic
// policy's mean return over `episodes` evaluation episodes.
template <class Act, class Agent = Ppo>
double train_and_evaluate(const std::string& id, const Kwargs& kwargs, const PpoConfig& config,
                          int num_envs, std::uint64_t seed, int episodes) {
  auto env = make_vector_env<Act>(id, kwargs, num_envs, AutoReset::kSameStep);
  Agent agent(env.observation_size(), env.single_action_space(), config, seed);
  agent.begin(env, seed);
  while (agent.env_steps() < config.total_steps) {
    agent.collect(env);
    agent.learn();
  }
  return testing::deterministic_mean_return<Act>(agent, id, kwargs, episodes);
}

TEST(Ppo_Learning, SolvesCartPoleWithAFixedSeed) {
  // The RL Zoo's CartPole settings and its 100k steps (2.5 s here): the end of
  // a shorter run, with the learning rate annealed only part way, is a matter
  // of luck.
  PpoConfig config;
  config.n_steps = 32;
  config.total_steps = 100000;
  config.gamma = 0.98;
  config.gae_lambda = 0.8;
  config.learning_rate = Schedule::linear(1e-3, 0.0, 1.0, "progress");
  config.n_epochs = 20;
  config.batch_size = 256;
  EXPECT_GE(train_and_evaluate<int>("CartPole-v1", {}, config, 8, 1, 10), 475.0);
}

TEST(A2c_Learning, SolvesCartPoleWithAFixedSeed) {
  // SB3's A2C defaults with 8 envs. A2C finds a solving policy and can lose it
  // again, so, like the apps' greedy checks, the deterministic policy is tried
  // whenever the last 10 training episodes average 475, until one passes.
  auto env = make_vector_env<int>("CartPole-v1", {}, 8, AutoReset::kSameStep);
  A2c agent(4, env.single_action_space(), A2cConfig{}, 3);
  agent.begin(env, 3);
  std::vector<double> returns;
  double best = 0;
  while (agent.env_steps() < 150000 && best < 475) {
    agent.collect(env);
    agent.learn();
    for (const auto& record : agent.finished_episodes()) returns.push_back(record.episode_return);
    if (returns.size() >= 10 && trailing_mean(returns, 10) >= 475) {
      best = std::max(best, testing::deterministic_mean_return<int>(agent, "CartPole-v1", {}, 10));
    }
  }
  EXPECT_GE(best, 475.0) << "after " << agent.env_steps() << " env steps";
}

TEST(Ppo_Learning, ContinuousLunarLanderImprovesOnARandomStart) {
  // Untrained, the Gaussian mean is near 0: main engine at half throttle or off,
  // side engines off; it crashes at about -230 on these seeds. 160k steps must
  // do clearly better (-150 to +130 on seeds 0-5, -33 on this one; solving
  // takes a million).
  PpoConfig config;
  config.n_steps = 256;
  config.total_steps = 163840;
  config.gamma = 0.99;
  config.gae_lambda = 0.95;
  config.learning_rate = Schedule::linear(1e-3, 0.0, 1.0, "progress");
  config.n_epochs = 4;
  config.batch_size = 64;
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
