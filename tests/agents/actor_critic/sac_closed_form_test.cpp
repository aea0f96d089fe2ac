// SAC's closed-form gradients equal autograd's through Sac's compute_*_loss()
// on batches that reach every branch: log stds clamped at the upper bound,
// saturated actions, terminated rows, the twin critics apart and
// tied; a log std held at the lower bound; and the agent uses them only where
// they are exactly right.
#include "agents/actor_critic/sac_closed_form.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "agents/actor_critic/sac.hpp"
#include "agents/torch_generator.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

constexpr int kObs = 3, kDims = 2, kRows = 64;
constexpr std::uint64_t kNoiseSeed = 99;

/// Autograd's gradients of the agent's own losses, with noise from a
/// generator seeded kNoiseSeed.
class Probe : public Sac {
 public:
  using Sac::Sac;
  double critic_loss(const ReplayBatch& batch, double alpha) {
    generator_.set_state(make_cpu_generator(kNoiseSeed).get_state());
    return compute_critic_loss(batch, alpha).item<double>();
  }
  torch::Tensor critic_by_autograd(const ReplayBatch& batch, double alpha) {
    generator_.set_state(make_cpu_generator(kNoiseSeed).get_state());
    const auto loss = compute_critic_loss(batch, alpha);
    critic_flat_->zero_grad();
    loss.backward();
    return critic_flat_->gradients().clone();
  }
  torch::Tensor actor_by_autograd(const ReplayBatch& batch, double alpha) {
    generator_.set_state(make_cpu_generator(kNoiseSeed).get_state());
    const auto sample = actor_->sample(batch.observations, generator_);
    const auto loss = compute_actor_loss(batch, sample, alpha);
    actor_flat_->zero_grad();
    loss.backward();
    return actor_flat_->gradients().clone();
  }
  FlatParameters& critic_flat() { return *critic_flat_; }
  FlatParameters& actor_flat() { return *actor_flat_; }
};

SacConfig config() {
  SacConfig c;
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

/// Moves the actor's output layer so that, on `observations`, the first
/// action dimension's log std straddles its upper bound (2) and its mean sits
/// near 10: some rows clamp, some saturate tanh to 1 in float.
void reach_the_upper_bound(Sac& agent, const torch::Tensor& observations) {
  torch::NoGradGuard no_grad;
  auto output = agent.actor()->network()->layers().back();
  const auto raw = agent.actor()->network()->forward(observations);
  output->bias[2] += 2 - raw.select(1, 2).median();
  output->bias[0] += 10 - raw.select(1, 0).median();
}

double max_difference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

void expect_agreement(Probe& agent, const ReplayBatch& batch, double alpha) {
  SacClosedForm closed_form(agent.actor(), agent.critic(), agent.critic_target());
  const auto critic = agent.critic_by_autograd(batch, alpha);
  agent.critic_flat().gradients().fill_(123.0f);  // every entry must be overwritten
  auto generator = make_cpu_generator(kNoiseSeed);
  const auto next_noise = at::randn({kRows, kDims}, generator);
  const auto step = closed_form.critic_gradient(
      batch, (batch.actions - torch::tensor({0.0f, 0.5f})) / torch::tensor({2.0f, 0.5f}),
      next_noise, alpha);
  EXPECT_LE(max_difference(agent.critic_flat().gradients(), critic),
            1e-5 * critic.abs().max().item<double>());
  EXPECT_NEAR(step.loss, agent.critic_loss(batch, alpha), 1e-5 * step.loss + 1e-6);

  const auto actor = agent.actor_by_autograd(batch, alpha);
  agent.actor_flat().gradients().fill_(123.0f);
  generator = make_cpu_generator(kNoiseSeed);
  const auto& sample = closed_form.sample(batch.observations, at::randn({kRows, kDims}, generator));
  const double loss = closed_form.actor_gradient(alpha);
  EXPECT_LE(max_difference(agent.actor_flat().gradients(), actor),
            1e-5 * actor.abs().max().item<double>());

  generator = make_cpu_generator(kNoiseSeed);
  const auto reference = agent.actor()->sample(batch.observations, generator);
  EXPECT_LE(max_difference(sample.action, reference.action), 1e-6);
  EXPECT_LE(max_difference(sample.log_prob, reference.log_prob),
            1e-5 * reference.log_prob.abs().max().item<double>());
  EXPECT_NEAR(loss, agent.compute_actor_loss(batch, reference, alpha).item<double>(),
              1e-5 * std::abs(loss) + 1e-6);
  EXPECT_NEAR(closed_form.sample_entropy(), -reference.log_prob.mean().item<double>(), 1e-4);
}

TEST(SacClosedForm_Unit, TheGradientsAreAutogradsAtTheBoundAndInBetween) {
  Probe agent(kObs, actions(), config(), 5);
  const auto batch = random_batch();
  reach_the_upper_bound(agent, batch.observations);
  const auto raw = agent.actor()->network()->forward(batch.observations);
  EXPECT_GT((raw.select(1, 2) > 2).sum().item<int>(), 0);
  EXPECT_GT((raw.select(1, 2) < 2).sum().item<int>(), 0);
  auto generator = make_cpu_generator(kNoiseSeed);
  const auto sample = agent.actor()->sample(batch.observations, generator);
  EXPECT_GT((sample.action.select(1, 0) == 1.0f).sum().item<int>(), 0) << "saturated rows";
  expect_agreement(agent, batch, 0.3);
}

TEST(SacClosedForm_Unit, NoGradientReachesALogStdHeldAtTheLowerBound) {
  // At std e^-20, u - mean rounds to a multiple of the mean's last bit, so
  // autograd's path through z = (u - mean) / std is rounding noise; the closed
  // form uses z = eps exactly. Here the bound holds every row, so no gradient
  // may reach that output.
  Probe agent(kObs, actions(), config(), 5);
  {
    torch::NoGradGuard no_grad;
    agent.actor()->network()->layers().back()->bias[3] = -30;
  }
  SacClosedForm closed_form(agent.actor(), agent.critic(), agent.critic_target());
  const auto batch = random_batch();
  auto generator = make_cpu_generator(kNoiseSeed);
  closed_form.sample(batch.observations, at::randn({kRows, kDims}, generator));
  closed_form.actor_gradient(0.3);
  const auto bias_gradient = agent.actor()->network()->layers().back()->bias.grad();
  EXPECT_EQ(bias_gradient[3].item<float>(), 0.0f);
  EXPECT_NE(bias_gradient[2].item<float>(), 0.0f);
}

TEST(SacClosedForm_Unit, TiedTwinsShareTheActorsGradient) {
  Probe agent(kObs, actions(), config(), 6);
  {
    torch::NoGradGuard no_grad;
    auto first = agent.critic()->first()->layers();
    auto second = agent.critic()->second()->layers();
    for (std::size_t k = 0; k < first.size(); ++k) {
      second[k]->weight.copy_(first[k]->weight);
      second[k]->bias.copy_(first[k]->bias);
    }
  }
  expect_agreement(agent, random_batch(), 0.05);
}

TEST(SacClosedForm_Unit, RefusesNetworksItCannotTake) {
  Sac agent(kObs, actions(), config(), 0);
  const TwinQ single(kObs, kDims, std::vector<int>{8}, /*twin=*/false);
  EXPECT_FALSE(SacClosedForm::supports(agent.actor(), single, single));
  EXPECT_THROW(SacClosedForm(agent.actor(), single, single), std::invalid_argument);
  EXPECT_TRUE(SacClosedForm::supports(agent.actor(), agent.critic(), agent.critic_target()));
}

/// A subclass that keeps the built-in losses but does not say so.
class Quiet : public Sac {
 public:
  using Sac::Sac;
};
/// One that says so.
class Declared : public Sac {
 public:
  using Sac::Sac;
  bool loss_is_builtin() const override { return true; }
};

template <class Agent>
std::unique_ptr<Agent> trained(SacConfig c, int steps) {
  c.learning_starts = 50;
  c.batch_size = 32;
  auto agent = std::make_unique<Agent>(3, Box(1, -2.0f, 2.0f), c, 2);
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, AutoReset::kSameStep);
  agent->begin(env, 2);
  while (agent->env_steps() < steps) agent->step(env);
  return agent;
}

TEST(SacClosedForm_Unit, TheAgentUsesItOnlyWhereItIsExact) {
  EXPECT_FALSE(trained<Sac>(config(), 49)->uses_closed_form_gradient()) << "before any update";
  EXPECT_TRUE(trained<Sac>(config(), 52)->uses_closed_form_gradient());
  EXPECT_TRUE(trained<Declared>(config(), 52)->uses_closed_form_gradient());
  EXPECT_FALSE(trained<Quiet>(config(), 52)->uses_closed_form_gradient());
  SacConfig off = config();
  off.closed_form_gradient = false;
  EXPECT_FALSE(trained<Sac>(off, 52)->uses_closed_form_gradient());
}

TEST(SacClosedForm_Unit, AClosedFormUpdateMatchesAnAutogradOne) {
  // The first update is autograd's in both; the second differs only in how
  // its gradients are taken, so every reported number agrees to rounding.
  SacConfig off = config();
  off.closed_form_gradient = false;
  const auto closed = trained<Sac>(config(), 51);
  const auto autograd = trained<Sac>(off, 51);
  const auto& a = closed->last_stats();
  const auto& b = autograd->last_stats();
  for (const auto& [x, y] : {std::pair{a.critic_loss, b.critic_loss},
                             {a.actor_loss, b.actor_loss},
                             {a.temperature_loss, b.temperature_loss},
                             {a.entropy, b.entropy},
                             {a.mean_q, b.mean_q}}) {
    EXPECT_NEAR(x, y, 1e-4 * std::abs(y) + 1e-6);
  }
  EXPECT_NEAR(closed->ent_coef(), autograd->ent_coef(), 1e-6);
}

}  // namespace
}  // namespace rl
