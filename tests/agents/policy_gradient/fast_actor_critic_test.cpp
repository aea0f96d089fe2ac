// The closed-form gradient of the policy-gradient loss equals what autograd
// gets from Ppo's and A2c's compute_loss(), on batches that exercise every
// branch: ratios clipped on both sides, value changes clipped, entropy bonus,
// advantage normalisation, discrete and Gaussian heads, tanh and relu.
#include "agents/policy_gradient/fast_actor_critic.hpp"

#include <gtest/gtest.h>

#include "agents/policy_gradient/a2c.hpp"
#include "agents/policy_gradient/ppo.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

// Both gradients of the same agent on the same batch.
template <class Agent>
class GradientProbe : public Agent {
 public:
  using Agent::Agent;

  torch::Tensor by_autograd(const RolloutBatch& batch, UpdateStats& stats) {
    const auto loss = this->compute_loss(batch, stats);
    this->flat_->zero_grad();
    loss.backward();
    return this->flat_->gradients().clone();
  }
  torch::Tensor in_closed_form(const RolloutBatch& batch, UpdateStats& stats) {
    this->flat_->gradients().fill_(123.0f);  // every entry must be overwritten
    FastActorCritic fast(this->network());
    fast.gradient(batch, this->closed_form_loss(), stats);
    return this->flat_->gradients().clone();
  }
};

RolloutBatch random_batch(ActorCritic network, bool continuous, int rows, int dims) {
  torch::manual_seed(17);
  RolloutBatch batch;
  batch.observations = torch::randn({rows, network->options().observation_size});
  batch.actions =
      continuous ? torch::randn({rows, dims}) : torch::randint(0, dims, {rows}, torch::kLong);
  torch::NoGradGuard no_grad;
  const auto now = network->evaluate(batch.observations, batch.actions);
  // Ratios from 0.5 to 1.5, so that some are clipped on either side.
  batch.log_probs = now.log_prob - torch::log(torch::rand({rows}) + 0.5);
  batch.advantages = torch::randn({rows}) * 2 + 0.3;
  batch.returns = torch::randn({rows});
  batch.values = now.value + torch::randn({rows}) * 0.3;  // some changes exceed clip_range_vf
  return batch;
}

void expect_same(const torch::Tensor& closed_form, const torch::Tensor& autograd) {
  const double scale = autograd.abs().max().item<double>();
  ASSERT_GT(scale, 0.0);
  EXPECT_LE((closed_form - autograd).abs().max().item<double>(), 1e-5 * scale);
}

void expect_same(const UpdateStats& closed_form, const UpdateStats& autograd) {
  EXPECT_NEAR(closed_form.policy_loss, autograd.policy_loss, 1e-5);
  EXPECT_NEAR(closed_form.value_loss, autograd.value_loss, 1e-5);
  EXPECT_NEAR(closed_form.entropy, autograd.entropy, 1e-5);
  EXPECT_NEAR(closed_form.approx_kl, autograd.approx_kl, 1e-5);
  EXPECT_NEAR(closed_form.clip_fraction, autograd.clip_fraction, 1e-9);
}

struct Case {
  const char* name;
  bool continuous;
  std::string activation;
  double clip_range, clip_range_vf, ent_coef;
  bool normalize_advantage;
};

class ClosedFormPpoGradient_Unit : public ::testing::TestWithParam<Case> {};

TEST_P(ClosedFormPpoGradient_Unit, EqualsAutograd) {
  const Case& c = GetParam();
  PpoConfig config;
  config.hidden = {16, 8};
  config.activation = c.activation;
  config.clip_range = c.clip_range;
  config.clip_range_vf = c.clip_range_vf;
  config.ent_coef = c.ent_coef;
  config.vf_coef = 0.7;
  config.normalize_advantage = c.normalize_advantage;
  const int dims = 3;
  const Space actions = c.continuous ? Space(Box(Eigen::VectorXf::Constant(dims, -1.0f),
                                                 Eigen::VectorXf::Constant(dims, 1.0f)))
                                     : Space(Discrete(dims));
  GradientProbe<Ppo> agent(5, actions, config, 4);
  const auto batch = random_batch(agent.network(), c.continuous, 64, dims);
  UpdateStats autograd_stats, closed_form_stats;
  const auto autograd = agent.by_autograd(batch, autograd_stats);
  const auto closed_form = agent.in_closed_form(batch, closed_form_stats);
  expect_same(closed_form, autograd);
  expect_same(closed_form_stats, autograd_stats);
  if (c.clip_range > 0) {
    EXPECT_GT(autograd_stats.clip_fraction, 0.1) << "the batch must exercise the clipping";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Heads, ClosedFormPpoGradient_Unit,
    ::testing::Values(Case{"DiscreteTanhClipped", false, "tanh", 0.2, 0.1, 0.01, true},
                      Case{"DiscreteReluUnclipped", false, "relu", 0.0, 0.0, 0.0, false},
                      Case{"GaussianTanhClipped", true, "tanh", 0.2, 0.1, 0.01, true},
                      Case{"GaussianReluEntropy", true, "relu", 0.3, 0.0, 0.05, false}),
    [](const auto& test) { return std::string(test.param.name); });

TEST(ClosedFormA2cGradient_Unit, EqualsAutograd) {
  for (bool continuous : {false, true}) {
    A2cConfig config;
    config.hidden = {16, 8};
    config.ent_coef = 0.02;
    const Space actions =
        continuous ? Space(Box(Eigen::VectorXf::Constant(2, -1.0f), Eigen::VectorXf::Ones(2)))
                   : Space(Discrete(2));
    GradientProbe<A2c> agent(5, actions, config, 6);
    const auto batch = random_batch(agent.network(), continuous, 40, 2);
    UpdateStats autograd_stats, closed_form_stats;
    const auto autograd = agent.by_autograd(batch, autograd_stats);
    expect_same(agent.in_closed_form(batch, closed_form_stats), autograd);
    expect_same(closed_form_stats, autograd_stats);
  }
}

// A KL penalty toward the collecting policy (PPO's adaptive-KL variant, with a
// fixed coefficient): zero on the first minibatch, where the policy has not
// moved yet, so a check of the first minibatch could not tell it from the
// built-in loss. It must be trained through autograd on every minibatch.
class PpoWithKlPenalty : public Ppo {
 public:
  using Ppo::Ppo;
  int loss_calls = 0;
  torch::Tensor compute_loss(const RolloutBatch& batch, UpdateStats& stats) override {
    ++loss_calls;
    const auto now = network()->evaluate(batch.observations, batch.actions);
    const auto kl = (batch.log_probs - now.log_prob).mean();
    return Ppo::compute_loss(batch, stats) + 3.0 * kl;
  }
};

TEST(Ppo_Unit, AnOverriddenLossIsTrainedThroughAutogradFromTheFirstMinibatch) {
  PpoConfig config;
  config.n_steps = 16;
  config.batch_size = 8;
  config.n_epochs = 3;
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  Ppo plain(4, env.single_action_space(), config, 1);
  PpoWithKlPenalty custom(4, env.single_action_space(), config, 1);
  EXPECT_TRUE(plain.uses_closed_form_gradient());
  EXPECT_FALSE(custom.uses_closed_form_gradient()) << "before its first minibatch";
  auto env_copy = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  plain.begin(env, 1);
  custom.begin(env_copy, 1);
  for (int rollout = 0; rollout < 2; ++rollout) {
    plain.collect(env);
    plain.learn();
    custom.collect(env_copy);
    custom.learn();
  }
  // 32 transitions in minibatches of 8, 3 epochs, 2 rollouts: every one through the override.
  EXPECT_EQ(custom.loss_calls, 2 * 3 * 4);
  EXPECT_FALSE(custom.uses_closed_form_gradient());
  // The penalty moves the policy less: after the same rollouts the two differ.
  EXPECT_FALSE(torch::equal(plain.parameters_snapshot(), custom.parameters_snapshot()));
}

// A subclass that keeps the built-in loss (it only counts its updates) says so
// through loss_is_builtin() and keeps the closed form: it trains exactly as Ppo.
class CountingPpo : public Ppo {
 public:
  using Ppo::Ppo;
  int learns = 0;
  void learn() override {
    ++learns;
    Ppo::learn();
  }

 protected:
  bool loss_is_builtin() const override { return true; }
};

TEST(Ppo_Unit, ASubclassThatKeepsTheBuiltInLossKeepsTheClosedForm) {
  PpoConfig config;
  config.n_steps = 16;
  config.batch_size = 8;
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  auto env_copy = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  Ppo plain(4, env.single_action_space(), config, 5);
  CountingPpo counting(4, env.single_action_space(), config, 5);
  plain.begin(env, 5);
  counting.begin(env_copy, 5);
  for (int rollout = 0; rollout < 2; ++rollout) {
    plain.collect(env), plain.learn();
    counting.collect(env_copy), counting.learn();
  }
  EXPECT_EQ(counting.learns, 2);
  EXPECT_TRUE(counting.uses_closed_form_gradient());
  EXPECT_TRUE(torch::equal(counting.parameters_snapshot(), plain.parameters_snapshot()));
}

}  // namespace
}  // namespace rl
