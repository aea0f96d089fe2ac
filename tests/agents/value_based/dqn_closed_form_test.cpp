// DQN's closed-form gradient equals autograd's through Dqn::compute_loss() for
// Double and plain targets, Huber and squared losses, uniform and
// importance-weighted rows, on batches with terminated rows and TD errors on
// both sides of Huber's bend; and the agent uses it only where it is exact.
#include "agents/value_based/dqn_closed_form.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <tuple>

#include "agents/value_based/dqn.hpp"
#include "envs/registry.hpp"

namespace rl {
namespace {

constexpr int kObs = 4, kActions = 3, kRows = 64;

/// Autograd's gradient of the agent's own loss.
class Probe : public Dqn {
 public:
  using Dqn::Dqn;
  std::tuple<torch::Tensor, double, double> by_autograd(const ReplayBatch& batch) {
    const auto loss = compute_loss(batch);
    online_flat_->zero_grad();
    loss.backward();
    return {online_flat_->gradients().clone(), loss.item<double>(), last_mean_q()};
  }
  FlatParameters& online_flat() { return *online_flat_; }
};

DqnConfig config(bool double_dqn, const std::string& loss, bool prioritized) {
  DqnConfig c;
  c.hidden = {16, 16};
  c.double_dqn = double_dqn;
  c.loss = loss;
  c.prioritized = prioritized;
  return c;
}

ReplayBatch random_batch() {
  torch::manual_seed(3);
  ReplayBatch batch;
  batch.observations = 2 * torch::randn({kRows, kObs});
  batch.next_observations = 2 * torch::randn({kRows, kObs});
  batch.actions = torch::randint(0, kActions, {kRows}, torch::kInt64);
  batch.rewards = 3 * torch::randn({kRows});  // TD errors beyond Huber's bend at 1, and within
  batch.terminated = (torch::rand({kRows}) < 0.3).to(torch::kFloat32);
  batch.discounts = torch::full({kRows}, 0.97f);
  batch.weights = torch::rand({kRows}) + 0.5;
  return batch;
}

class DqnClosedForm_Unit : public ::testing::TestWithParam<std::tuple<bool, std::string, bool>> {};

TEST_P(DqnClosedForm_Unit, TheGradientIsAutogradsForEveryTargetAndLoss) {
  const auto& [double_dqn, loss, prioritized] = GetParam();
  Probe agent(kObs, kActions, config(double_dqn, loss, prioritized), 5);
  const auto batch = random_batch();
  // Targets apart from the online network, as after some training.
  {
    torch::NoGradGuard no_grad;
    agent.target()->head()->bias.add_(torch::tensor({0.8f, -0.5f, 0.3f}));
  }
  {
    // Double DQN's choice differs from the target's own on some rows, so
    // taking the wrong network's argmax would show.
    torch::NoGradGuard no_grad;
    const auto online_choice = agent.online()->forward(batch.next_observations).argmax(1);
    const auto target_choice = agent.target()->forward(batch.next_observations).argmax(1);
    ASSERT_GT((online_choice != target_choice).sum().item<int>(), 0);
  }
  DqnClosedForm closed_form(agent.online(), agent.target());
  const auto [gradient, expected_loss, expected_mean_q] = agent.by_autograd(batch);
  agent.online_flat().gradients().fill_(123.0f);  // every entry must be overwritten
  torch::Tensor td_errors;
  const auto step = closed_form.gradient(
      batch, double_dqn,
      loss == "huber" ? DqnClosedForm::Loss::kHuber : DqnClosedForm::Loss::kSquared, prioritized,
      td_errors);
  EXPECT_LE((agent.online_flat().gradients() - gradient).abs().max().item<double>(),
            1e-5 * gradient.abs().max().item<double>());
  EXPECT_NEAR(step.loss, expected_loss, 1e-5 * expected_loss + 1e-6);
  EXPECT_NEAR(step.mean_q, expected_mean_q, 1e-5);
  if (prioritized) {
    EXPECT_LE((td_errors - agent.last_td_errors()).abs().max().item<double>(), 1e-5);
  }
  const auto errors = td_errors.abs();
  EXPECT_GT((errors > 1).sum().item<int>(), 0) << "rows beyond Huber's bend";
  EXPECT_GT((errors < 1).sum().item<int>(), 0) << "rows within it";
}

INSTANTIATE_TEST_SUITE_P(TargetsLossesAndWeights, DqnClosedForm_Unit,
                         ::testing::Combine(::testing::Bool(), ::testing::Values("huber", "mse"),
                                            ::testing::Bool()));

TEST(DqnClosedFormNetworks_Unit, RefusesNetworksItCannotTake) {
  const auto network = [](const std::function<void(QNetworkOptions&)>& change) {
    QNetworkOptions options{kObs, kActions, {16}, false};
    change(options);
    return QNetwork(options);
  };
  const QNetwork plain = network([](QNetworkOptions&) {});
  EXPECT_TRUE(DqnClosedForm::supports(plain, plain));
  for (const QNetwork& other :
       {network([](QNetworkOptions& o) { o.dueling = true; }), network([](QNetworkOptions& o) {
          o.distribution = ValueDistribution::kCategorical;
          o.atoms = 11;
        }),
        network([](QNetworkOptions& o) { o.noisy_sigma = 0.5; })}) {
    EXPECT_FALSE(DqnClosedForm::supports(other, other));
    EXPECT_FALSE(DqnClosedForm::supports(plain, other));
    EXPECT_THROW(DqnClosedForm(other, other), std::invalid_argument);
  }
}

/// A subclass that keeps the built-in loss but does not say so.
class Quiet : public Dqn {
 public:
  using Dqn::Dqn;
};
/// One that says so.
class Declared : public Dqn {
 public:
  using Dqn::Dqn;
  bool loss_is_builtin() const override { return true; }
};

template <class Agent>
std::unique_ptr<Agent> trained(DqnConfig c, int steps) {
  c.learning_starts = 40;
  c.batch_size = 32;
  c.train_freq = 1;  // one update per step from step 40
  auto agent = std::make_unique<Agent>(4, 2, c, 2);
  auto env = make_vector_env<int>("CartPole-v1", {}, 1, AutoReset::kSameStep);
  agent->begin(env, 2);
  while (agent->env_steps() < steps) agent->step(env);
  return agent;
}

TEST(DqnClosedFormNetworks_Unit, TheAgentUsesItOnlyWhereItIsExact) {
  const auto plain = config(true, "huber", false);
  EXPECT_FALSE(trained<Dqn>(plain, 39)->uses_closed_form_gradient()) << "before any update";
  EXPECT_TRUE(trained<Dqn>(plain, 41)->uses_closed_form_gradient());
  EXPECT_TRUE(trained<Declared>(plain, 41)->uses_closed_form_gradient());
  EXPECT_FALSE(trained<Quiet>(plain, 41)->uses_closed_form_gradient());
  auto off = plain;
  off.closed_form_gradient = false;
  EXPECT_FALSE(trained<Dqn>(off, 41)->uses_closed_form_gradient());
  auto dueling = plain;
  dueling.dueling = true;
  EXPECT_FALSE(trained<Dqn>(dueling, 41)->uses_closed_form_gradient());
}

TEST(DqnClosedFormNetworks_Unit, ClosedFormUpdatesMatchAutogradOnes) {
  // The first update (step 40) is autograd's in both; the next three differ
  // only in how their gradients are taken, so the reported numbers agree to
  // rounding.
  for (const bool prioritized : {false, true}) {
    auto on = config(true, "huber", prioritized);
    auto off = on;
    off.closed_form_gradient = false;
    const auto closed = trained<Dqn>(on, 43);
    const auto autograd = trained<Dqn>(off, 43);
    ASSERT_TRUE(closed->uses_closed_form_gradient());
    EXPECT_NEAR(closed->last_loss(), autograd->last_loss(), 1e-4 * autograd->last_loss() + 1e-6);
    EXPECT_NEAR(closed->last_mean_q(), autograd->last_mean_q(), 1e-4);
    if (prioritized) {
      EXPECT_LE((closed->last_td_errors() - autograd->last_td_errors()).abs().max().item<double>(),
                1e-4);
    }
  }
}

}  // namespace
}  // namespace rl
