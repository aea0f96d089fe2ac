// Rainbow's parts on hand-computed numbers (the C51 projection, the quantile
// Huber loss, the noisy layer's factorised noise), the distributional and
// noisy networks' export (in C++ and in Python), an exact resume with every
// component on, and a short CartPole run.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <torch/script.h>

#include <cmath>

#include "agents/torch_runtime.hpp"
#include "agents/value_based/distributional.hpp"
#include "agents/value_based/dqn.hpp"
#include "agents/value_based/noisy_linear.hpp"
#include "agents/value_based/q_policy_export.hpp"
#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"
#include "tests/support/python_policy.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::scratch_path("rainbow_test", name); }

void expect_tensor_near(const torch::Tensor& actual, const std::vector<float>& expected) {
  const auto flat = actual.flatten().contiguous();
  ASSERT_EQ(flat.numel(), static_cast<std::int64_t>(expected.size()));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(flat[static_cast<std::int64_t>(i)].item<float>(), expected[i], 1e-6) << "at " << i;
  }
}

TEST(Distributional_Unit, TheC51ProjectionSplitsMassBetweenNeighbours) {
  // Atoms 0, 1, 2. Row 0: r = 0.5, continuation 0.5 moves them to 0.5, 1, 1.5:
  // the outer atoms' mass splits in halves, the middle one lands on atom 1.
  // Row 1: a terminal with r = 2.7, clipped to v_max. Row 2: r = -1 at a
  // terminal, clipped to v_min. Row 3: r = 1, continuation 1 shifts by one
  // atom, and the top atom's mass piles on v_max.
  const auto probabilities = torch::tensor({0.2f, 0.5f, 0.3f}).repeat({4, 1});
  const auto projected =
      categorical_projection(probabilities, torch::tensor({0.5f, 2.7f, -1.0f, 1.0f}),
                             torch::tensor({0.5f, 0.0f, 0.0f, 1.0f}), 0.0, 2.0);
  expect_tensor_near(projected, {0.1f, 0.75f, 0.15f,  //
                                 0.0f, 0.0f, 1.0f,    //
                                 1.0f, 0.0f, 0.0f,    //
                                 0.0f, 0.2f, 0.8f});
  // Off the grid: r = 0.25 with continuation 1 puts each atom a quarter of the
  // way to the next; five atoms over [-1, 1] (spacing 0.5).
  const auto five = categorical_projection(torch::tensor({{0.0f, 1.0f, 0.0f, 0.0f, 0.0f}}),
                                           torch::tensor({0.25f}), torch::tensor({1.0f}), -1, 1);
  expect_tensor_near(five, {0.0f, 0.5f, 0.5f, 0.0f, 0.0f});
}

TEST(Distributional_Unit, TheQuantileHuberLossOnHandComputedNumbers) {
  // Two quantiles at tau = 0.25 and 0.75, theta = (0, 1), one target.
  const auto theta = torch::tensor({{0.0f, 1.0f}});
  expect_tensor_near(quantile_midpoints(2), {0.25f, 0.75f});
  // Target 2: u = (2, 1); Huber (kappa 1) 1.5 and 0.5; weights 0.25, 0.75.
  expect_tensor_near(quantile_huber_loss(theta, torch::tensor({{2.0f}}), 1.0), {0.75f});
  // Target 0.5: u = (0.5, -0.5); Huber 0.125 each; weights 0.25, |0.75 - 1|.
  expect_tensor_near(quantile_huber_loss(theta, torch::tensor({{0.5f}}), 1.0), {0.0625f});
  // kappa 0: the pinball loss, |u| weighted: 0.25 * 0.5 + 0.25 * 0.5.
  expect_tensor_near(quantile_huber_loss(theta, torch::tensor({{0.5f}}), 0.0), {0.25f});
  // Two targets are averaged: (0.75 + 0.0625) / 2.
  expect_tensor_near(quantile_huber_loss(theta, torch::tensor({{2.0f, 0.5f}}), 1.0), {0.40625f});
}

TEST(NoisyLinear_Unit, FactorisedNoiseOnHandComputedNumbers) {
  NoisyLinear layer(2, 1, /*sigma0=*/0.5);
  EXPECT_EQ(layer->parameters().size(), 4u);  // means and sigmas
  expect_tensor_near(layer->weight_sigma(), {0.5f / std::sqrt(2.0f), 0.5f / std::sqrt(2.0f)});
  // eps_in = f(4, -1) = (2, -1), eps_out = f(9) = 3.
  layer->set_noise(torch::tensor({4.0f, -1.0f, 9.0f}));
  expect_tensor_near(layer->weight_epsilon(), {6.0f, -3.0f});
  expect_tensor_near(layer->bias_epsilon(), {3.0f});
  {
    torch::NoGradGuard no_grad;
    layer->mean()->weight.copy_(torch::tensor({{1.0f, 2.0f}}));
    layer->mean()->bias.fill_(0.5f);
    layer->weight_sigma().copy_(torch::tensor({{0.1f, 0.2f}}));
    layer->bias_sigma().fill_(0.3f);
  }
  const auto x = torch::tensor({{1.0f, 1.0f}});
  // Training: (1 + 0.1 * 6) + (2 + 0.2 * -3) + 0.5 + 0.3 * 3 = 1.6 + 1.4 + 1.4.
  expect_tensor_near(layer->forward(x), {4.4f});
  layer->eval();  // the means alone: 1 + 2 + 0.5
  expect_tensor_near(layer->forward(x), {3.5f});
  NoisyLinear plain(2, 1, 0.0);
  EXPECT_EQ(plain->parameters().size(), 2u);
  EXPECT_FALSE(plain->noisy());
}

QNetworkOptions options_for(ValueDistribution distribution, bool dueling, bool noisy) {
  QNetworkOptions options{4, 3, {16, 8}, dueling};
  options.distribution = distribution;
  options.atoms = distribution == ValueDistribution::kExpected ? 1 : 7;
  options.v_min = -5;
  options.v_max = 5;
  options.noisy_sigma = noisy ? 0.5 : 0.0;
  return options;
}

TEST(RainbowNetwork_Unit, DistributionsAndTheirExpectedValues) {
  torch::manual_seed(3);
  QNetwork network(options_for(ValueDistribution::kCategorical, /*dueling=*/true, false));
  const auto obs = torch::randn({5, 4});
  torch::NoGradGuard no_grad;
  const auto logits = network->outputs(obs);
  ASSERT_EQ(logits.sizes(), (std::vector<std::int64_t>{5, 3, 7}));
  const auto support = torch::linspace(-5, 5, 7);
  const auto expected = (torch::softmax(logits, 2) * support).sum(2);
  EXPECT_TRUE(torch::allclose(network->forward(obs), expected, 1e-6, 1e-6));
  // The dueling streams combine per atom: the advantages' mean over actions
  // is taken out of every atom's logit.
  const auto hidden = torch::relu(
      network->hidden_layers()[1]->forward(torch::relu(network->hidden_layers()[0]->forward(obs))));
  const auto advantage = network->head()->forward(hidden).view({5, 3, 7});
  const auto value = network->value()->forward(hidden).view({5, 1, 7});
  EXPECT_TRUE(torch::allclose(logits, value + advantage - advantage.mean(1, true), 1e-6, 1e-6));

  QNetwork quantiles(options_for(ValueDistribution::kQuantile, false, false));
  EXPECT_TRUE(torch::allclose(quantiles->forward(obs), quantiles->outputs(obs).mean(2)));
}

class RainbowExport_Unit
    : public ::testing::TestWithParam<std::tuple<ValueDistribution, bool, bool>> {};

TEST_P(RainbowExport_Unit, ThePolicyFileIsTheGreedyNetwork) {
  const auto [distribution, dueling, noisy] = GetParam();
  torch::manual_seed(9);
  QNetwork network(options_for(distribution, dueling, noisy));
  at::Generator generator = at::detail::createCPUGenerator(4);
  network->reset_noise(generator);
  const auto path =
      scratch(fmt::format("policy_{}_{}_{}.pt", static_cast<int>(distribution), dueling, noisy));
  save_q_policy(network, path);
  const auto obs = torch::randn({12, 4});
  torch::NoGradGuard no_grad;
  const auto noisy_q = network->forward(obs);
  network->eval();  // the greedy policy: a noisy layer's means
  const auto greedy_q = network->forward(obs);
  if (noisy) {
    EXPECT_FALSE(torch::allclose(noisy_q, greedy_q)) << "the noise changes Q";
  }
  auto loaded = torch::jit::load(path.string());
  EXPECT_TRUE(
      torch::allclose(loaded.get_method("q_values")({obs}).toTensor(), greedy_q, 1e-5, 1e-5));
  if (!dueling || distribution == ValueDistribution::kExpected) return;  // Python once per head
  const nlohmann::json from_python =
      rl::testing::python_forward(RL_SYSTEM_PYTHON, path, obs, scratch("").parent_path());
  const auto python = from_python.get<std::vector<long>>();
  const auto actions = greedy_q.argmax(1);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(python[i], actions[i].item<long>()) << "row " << i;
}

INSTANTIATE_TEST_SUITE_P(
    DistributionDuelingNoisy, RainbowExport_Unit,
    ::testing::Values(std::make_tuple(ValueDistribution::kCategorical, true, true),
                      std::make_tuple(ValueDistribution::kCategorical, false, false),
                      std::make_tuple(ValueDistribution::kQuantile, true, false),
                      std::make_tuple(ValueDistribution::kQuantile, false, true),
                      std::make_tuple(ValueDistribution::kExpected, true, true)));

/// The shipped `rainbow` CartPole config (apps/cartpole_dqn/configs/rainbow.yaml).
DqnConfig rainbow_config() {
  DqnConfig config;
  config.hidden = {128, 128};
  config.total_steps = 50000;
  config.learning_rate = Schedule::linear(2.5e-3, 1e-3, 1.0, "progress");
  config.batch_size = 128;
  config.learning_starts = 1000;
  config.train_freq = 2;
  config.target_update_interval = 250;
  config.epsilon = Schedule::constant(0.0);
  config.noisy = true;
  config.noisy_sigma = 0.25;
  config.distributional = "c51";
  config.v_min = 0;
  config.v_max = 100;
  config.dueling = true;
  config.prioritized = true;
  config.prioritized_alpha = 0.5;
  config.n_step = 3;
  return config;
}

TEST(Rainbow_Unit, AResumedRunContinuesExactly) {
  for (const char* distribution : {"c51", "qr"}) {
    DqnConfig config = rainbow_config();
    config.distributional = distribution;
    config.learning_starts = 100;
    config.hidden = {32, 32};  // small: the test is of the state, not of learning
    config.batch_size = 32;
    auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
    Dqn agent(4, 2, config, 5);
    agent.begin(env, 5);
    while (agent.env_steps() < 300) agent.step(env);
    const auto dir = scratch(std::string("checkpoint_") + distribution);
    agent.save_checkpoint(dir, env);
    while (agent.env_steps() < 500) agent.step(env);

    auto env_copy = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
    Dqn copy(4, 2, config, 5);
    copy.load_checkpoint(dir, env_copy);
    while (copy.env_steps() < 500) copy.step(env_copy);
    EXPECT_TRUE(torch::equal(agent.parameters_snapshot(), copy.parameters_snapshot()))
        << distribution;
    EXPECT_EQ(agent.last_loss(), copy.last_loss()) << distribution;
    EXPECT_EQ(agent.last_mean_q(), copy.last_mean_q()) << distribution;
  }
}

TEST(Rainbow_Unit, BadSettingsAreNamed) {
  const auto message_of = [](const DqnConfig& config) {
    try {
      config.validate();
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  DqnConfig config = rainbow_config();
  config.v_max = config.v_min;
  EXPECT_NE(message_of(config).find("v_min < v_max"), std::string::npos) << message_of(config);
  config = rainbow_config();
  config.atoms = 1;
  EXPECT_NE(message_of(config).find("atoms"), std::string::npos);
  config = rainbow_config();
  config.loss = "mse";
  EXPECT_NE(message_of(config).find("loss"), std::string::npos);
  config = rainbow_config();
  config.noisy_sigma = 0;
  EXPECT_NE(message_of(config).find("noisy_sigma"), std::string::npos);
  config = rainbow_config();
  config.distributional = "iqn";
  EXPECT_NE(message_of(config).find("distributional"), std::string::npos);
}

TEST(Rainbow_Learning, LearnsCartPoleExploringByNoiseAlone) {
  set_torch_threads(1);
  Dqn agent(4, 2, rainbow_config(), /*seed=*/1);
  auto env = make_vector_env<int>("CartPole-v1", {}, 4, AutoReset::kSameStep);
  agent.begin(env, 1);
  double best_greedy = 0;
  while (agent.env_steps() < 20000 && best_greedy < 475) {
    for (int i = 0; i < 500; ++i) agent.step(env);
    auto check = make_env<Eigen::VectorXf, int>("CartPole-v1");
    const auto result =
        evaluate<Eigen::VectorXf, int>(*check, 5, 77, [&](const Eigen::VectorXf& obs) {
          return agent.greedy(torch::from_blob(const_cast<float*>(obs.data()), {1, 4}))[0];
        });
    best_greedy = std::max(best_greedy, mean_std(result.returns).mean);
  }
  EXPECT_GE(best_greedy, 475.0) << "after " << agent.env_steps() << " env steps";
  EXPECT_EQ(agent.epsilon(), 0.0) << "the noisy layers were the only exploration";
}

}  // namespace
}  // namespace rl
