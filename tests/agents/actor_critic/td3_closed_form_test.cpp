// TD3's closed-form gradients equal autograd's through Td3's compute_*_loss()
// on batches that reach every branch: target smoothing clipped at the Box's
// edge, saturated actions, terminated rows, twin critics and DDPG's single
// one; and the agent uses them only where they are exactly right.
#include "agents/actor_critic/td3_closed_form.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "agents/actor_critic/td3.hpp"
#include "agents/torch_generator.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

constexpr int kObs = 3, kDims = 2, kRows = 64;
constexpr std::uint64_t kNoiseSeed = 99;

/// Autograd's gradients of the agent's own losses, with target noise from a
/// generator seeded kNoiseSeed.
class Probe : public Td3 {
 public:
  using Td3::Td3;
  std::pair<torch::Tensor, double> critic_by_autograd(const ReplayBatch& batch) {
    generator_.set_state(make_cpu_generator(kNoiseSeed).get_state());
    const auto loss = compute_critic_loss(batch);
    critic_flat_->zero_grad();
    loss.backward();
    return {critic_flat_->gradients().clone(), loss.item<double>()};
  }
  std::pair<torch::Tensor, double> actor_by_autograd(const ReplayBatch& batch) {
    const auto loss = compute_actor_loss(batch);
    actor_flat_->zero_grad();
    loss.backward();
    return {actor_flat_->gradients().clone(), loss.item<double>()};
  }
  FlatParameters& critic_flat() { return *critic_flat_; }
  FlatParameters& actor_flat() { return *actor_flat_; }
  DeterministicActor actor_target() {
    built();
    return actor_target_;
  }
  TwinQ critic_target() {
    built();
    return critic_target_;
  }
};

Td3Config config() {
  Td3Config c;
  c.hidden = {16, 16};
  return c;
}

Box actions() { return Box(Eigen::Vector2f(-2, 0), Eigen::Vector2f(2, 1)); }

ReplayBatch random_batch() {
  torch::manual_seed(3);
  ReplayBatch batch;
  batch.observations = 2 * torch::randn({kRows, kObs});
  batch.next_observations = 2 * torch::randn({kRows, kObs});
  batch.actions = torch::stack({4 * torch::rand({kRows}) - 2, torch::rand({kRows})}, 1);
  batch.rewards = torch::randn({kRows});
  batch.terminated = (torch::rand({kRows}) < 0.3).to(torch::kFloat32);
  batch.discounts = torch::full({kRows}, 0.99f);
  batch.weights = torch::ones({kRows});
  return batch;
}

torch::Tensor unit_actions(const ReplayBatch& batch) {
  return (batch.actions - torch::tensor({0.0f, 0.5f})) / torch::tensor({2.0f, 0.5f});
}

/// Moves both actors' first output so that it sits near 0.9 before tanh's
/// edge on the median row: some target actions then clip at 1 once smoothed,
/// and some online ones pass 0.99.
void near_the_edge(Probe& agent, const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  for (const auto& actor : {agent.actor(), agent.actor_target()}) {
    auto output = actor->network()->layers().back();
    const auto raw = actor->network()->forward(observations);
    output->bias[0] += 2.5 - raw.select(1, 0).median();
  }
}

double max_difference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

void expect_agreement(Probe& agent, const ReplayBatch& batch) {
  Td3ClosedForm closed_form(agent.actor(), agent.actor_target(), agent.critic(),
                            agent.critic_target());
  const auto [critic, critic_loss] = agent.critic_by_autograd(batch);
  agent.critic_flat().gradients().fill_(123.0f);  // every entry must be overwritten
  auto generator = make_cpu_generator(kNoiseSeed);
  const auto& c = agent.config();
  const auto noise =
      c.target_policy_noise > 0 ? at::randn({kRows, kDims}, generator) : torch::Tensor();
  const auto step = closed_form.critic_gradient(batch, unit_actions(batch), noise,
                                                c.target_policy_noise, c.target_noise_clip);
  EXPECT_LE(max_difference(agent.critic_flat().gradients(), critic),
            1e-5 * critic.abs().max().item<double>());
  EXPECT_NEAR(step.loss, critic_loss, 1e-5 * critic_loss + 1e-6);
  const auto q1 = agent.critic()->q1(batch.observations, unit_actions(batch));
  EXPECT_NEAR(step.mean_q, q1.mean().item<double>(), 1e-5);

  const auto [actor, actor_loss] = agent.actor_by_autograd(batch);
  agent.actor_flat().gradients().fill_(123.0f);
  const double loss = closed_form.actor_gradient(batch.observations);
  EXPECT_LE(max_difference(agent.actor_flat().gradients(), actor),
            1e-5 * actor.abs().max().item<double>());
  EXPECT_NEAR(loss, actor_loss, 1e-5 * std::abs(actor_loss) + 1e-6);

  const auto mu = agent.actor()->forward(batch.observations);
  EXPECT_DOUBLE_EQ(closed_form.saturation(batch.observations),
                   (mu.abs() > 0.99f).to(torch::kFloat32).mean().item<double>());
}

TEST(Td3ClosedForm_Unit, TheGradientsAreAutogradsWithSmoothingAtTheEdge) {
  // A tight clip on the target noise, so that both clips act on many rows.
  Td3Config c = config();
  c.target_noise_clip = 0.1;
  Probe agent(kObs, actions(), c, 5);
  const auto batch = random_batch();
  near_the_edge(agent, batch.observations);
  const auto mu = agent.actor()->forward(batch.observations).select(1, 0);
  EXPECT_GT((mu > 0.99f).sum().item<int>(), 0) << "saturated rows";
  EXPECT_GT((mu < 0.99f).sum().item<int>(), 0) << "rows inside";
  auto generator = make_cpu_generator(kNoiseSeed);
  const auto noise = at::randn({kRows, kDims}, generator);
  const double sigma = c.target_policy_noise, clip = c.target_noise_clip;
  EXPECT_GT(((sigma * noise).abs() > clip).sum().item<int>(), 0) << "noise clipped";
  EXPECT_GT(((sigma * noise).abs() < clip).sum().item<int>(), 0) << "noise kept";
  const auto smoothed = smoothed_target_actions(
      agent.actor_target()->forward(batch.next_observations), noise, sigma, clip);
  EXPECT_GT((smoothed.select(1, 0) == 1.0f).sum().item<int>(), 0) << "targets clipped at 1";
  expect_agreement(agent, batch);
}

TEST(Td3ClosedForm_Unit, DdpgsSingleCriticCountsTwiceInTheLoss) {
  Td3Config ddpg = ddpg_config();
  ddpg.hidden = {16, 16};
  Probe agent(kObs, actions(), ddpg, 7);
  ASSERT_FALSE(agent.critic()->twin());
  expect_agreement(agent, random_batch());
}

TEST(Td3ClosedForm_Unit, RefusesNetworksItCannotTake) {
  Td3 agent(kObs, actions(), config(), 0);
  const TwinQ single(kObs, kDims, std::vector<int>{16, 16}, /*twin=*/false);
  EXPECT_FALSE(Td3ClosedForm::supports(agent.actor(), agent.actor(), agent.critic(), single));
  EXPECT_THROW(Td3ClosedForm(agent.actor(), agent.actor(), agent.critic(), single),
               std::invalid_argument);

  class OtherActor : public DeterministicActorImpl {
   public:
    using DeterministicActorImpl::DeterministicActorImpl;
    torch::Tensor forward(torch::Tensor observations) override {
      return 0.5 * DeterministicActorImpl::forward(observations);
    }
  };
  const DeterministicActor other(std::shared_ptr<DeterministicActorImpl>(
      std::make_shared<OtherActor>(kObs, kDims, std::vector<int>{16})));
  EXPECT_FALSE(Td3ClosedForm::supports(other, agent.actor(), agent.critic(), agent.critic()));
  EXPECT_TRUE(
      Td3ClosedForm::supports(agent.actor(), agent.actor(), agent.critic(), agent.critic()));
}

/// A subclass that keeps the built-in losses but does not say so.
class Quiet : public Td3 {
 public:
  using Td3::Td3;
};
/// One that says so.
class Declared : public Td3 {
 public:
  using Td3::Td3;
  bool loss_is_builtin() const override { return true; }
};

template <class Agent>
std::unique_ptr<Agent> trained(Td3Config c, int steps) {
  c.learning_starts = 50;
  c.batch_size = 32;
  auto agent = std::make_unique<Agent>(3, Box(1, -2.0f, 2.0f), c, 2);
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, AutoReset::kSameStep);
  agent->begin(env, 2);
  while (agent->env_steps() < steps) agent->step(env);
  return agent;
}

TEST(Td3ClosedForm_Unit, TheAgentUsesItOnlyWhereItIsExact) {
  // One update at step 50, one per step after it; the first actor step is
  // the second update's.
  EXPECT_FALSE(trained<Td3>(config(), 50)->uses_closed_form_gradient()) << "critics compared only";
  EXPECT_TRUE(trained<Td3>(config(), 52)->uses_closed_form_gradient());
  EXPECT_TRUE(trained<Declared>(config(), 52)->uses_closed_form_gradient());
  EXPECT_FALSE(trained<Quiet>(config(), 52)->uses_closed_form_gradient());
  Td3Config off = config();
  off.closed_form_gradient = false;
  EXPECT_FALSE(trained<Td3>(off, 52)->uses_closed_form_gradient());
  Td3Config ddpg = ddpg_config();
  ddpg.hidden = config().hidden;
  EXPECT_TRUE(trained<Td3>(ddpg, 51)->uses_closed_form_gradient())
      << "DDPG steps its actor at once";
}

TEST(Td3ClosedForm_Unit, ClosedFormUpdatesMatchAutogradOnes) {
  // The first two updates are autograd's in both; the next three differ only
  // in how their gradients are taken, so every reported number agrees to
  // rounding.
  Td3Config off = config();
  off.closed_form_gradient = false;
  const auto closed = trained<Td3>(config(), 54);
  const auto autograd = trained<Td3>(off, 54);
  ASSERT_TRUE(closed->uses_closed_form_gradient());
  const auto& a = closed->last_stats();
  const auto& b = autograd->last_stats();
  for (const auto& [x, y] : {std::pair{a.critic_loss, b.critic_loss},
                             {a.actor_loss, b.actor_loss},
                             {a.mean_q, b.mean_q},
                             {a.saturation, b.saturation}}) {
    EXPECT_NEAR(x, y, 1e-4 * std::abs(y) + 1e-6);
  }
}

}  // namespace
}  // namespace rl
