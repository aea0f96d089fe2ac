// SAC: the squashed Gaussian's log-probability and the temperature loss on
// hand-computed numbers, the exported policy against the live actor (in C++
// and in Python), a subclass whose every hook runs, an exact resume, and a
// short learning run on Pendulum-v1.
#include "agents/actor_critic/sac.hpp"

#include <gtest/gtest.h>
#include <torch/script.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "agents/torch_runtime.hpp"
#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"
#include "tests/support/python_policy.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/swing_up.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::scratch_path("sac_test", name); }

torch::Tensor column(std::initializer_list<float> values) {
  return torch::tensor(std::vector<float>(values)).unsqueeze(1);
}

TEST(SacMath_Unit, TheSquashedLogProbabilityCorrectsForTanh) {
  const double log_sqrt_2pi = 0.5 * std::log(2 * M_PI);
  // u = 0 at the mean, std 1: the standard normal's log density, and tanh's
  // slope there is 1.
  auto at_mean = squashed_gaussian_log_prob(column({0}), column({0}), column({0}));
  EXPECT_NEAR(at_mean.item<double>(), -log_sqrt_2pi, 1e-6);
  // u = 1, mean 0.5, std 0.5: z = 1, so log N = -0.5 - log 0.5 - log sqrt(2 pi)
  // = -0.7257914; log(1 - tanh(1)^2) = -0.8675617; their difference 0.1417703.
  auto off_mean = squashed_gaussian_log_prob(column({1}), column({0.5}),
                                             column({static_cast<float>(std::log(0.5))}));
  EXPECT_NEAR(off_mean.item<double>(), 0.1417703, 1e-5);
  // u = 20: tanh(u) rounds to 1 in float, yet the correction stays finite:
  // log(1 - tanh(20)^2) = log 4 - 40 = -38.6137056.
  auto saturated = squashed_gaussian_log_prob(column({20}), column({20}), column({0}));
  EXPECT_NEAR(saturated.item<double>(), -log_sqrt_2pi + 38.6137056, 1e-4);
  // Two dimensions sum.
  auto both =
      squashed_gaussian_log_prob(torch::tensor({{0.0f, 1.0f}}), torch::tensor({{0.0f, 0.5f}}),
                                 torch::tensor({{0.0f, static_cast<float>(std::log(0.5))}}));
  EXPECT_NEAR(both.item<double>(), -log_sqrt_2pi + 0.1417703, 1e-5);
}

SacConfig small_config() {
  SacConfig config;
  config.hidden = {32, 32};
  config.batch_size = 32;
  config.learning_starts = 100;
  config.buffer_size = 5000;
  config.total_steps = 1000;
  return config;
}

Box pendulum_actions() { return Box(1, -2.0f, 2.0f); }

TEST(SacMath_Unit, TheTemperatureLossPullsTowardTheTargetEntropy) {
  SacConfig config = small_config();
  config.ent_coef = 0.5;
  Sac agent(3, pendulum_actions(), config, 0);
  agent.actor();  // built
  EXPECT_NEAR(agent.ent_coef(), 0.5, 1e-6);
  EXPECT_EQ(agent.target_entropy(), -1.0);
  // -(log 0.5 * ((1 - 1) + (3 - 1)) / 2) = log 2.
  const auto loss = agent.compute_temperature_loss(torch::tensor({1.0f, 3.0f}));
  EXPECT_NEAR(loss.item<double>(), std::log(2.0), 1e-6);
}

TEST(SacExport_Unit, ThePolicyFileActsAsTheLiveActorInCppAndPython) {
  Sac agent(3, Box(Eigen::Vector2f(-2, 0), Eigen::Vector2f(2, 1)), small_config(), 3);
  const auto path = scratch("policy.pt");
  agent.export_policy(path);
  torch::manual_seed(5);
  const auto obs = torch::randn({16, 3});
  const auto live = agent.act_deterministic(obs);
  auto loaded = torch::jit::load(path.string());
  const auto from_file = loaded.forward({obs}).toTensor();
  ASSERT_EQ(from_file.sizes(), (std::vector<std::int64_t>{16, 2}));
  const auto python =
      testing::python_forward(RL_SYSTEM_PYTHON, path, obs, scratch("").parent_path());
  for (int i = 0; i < 16; ++i) {
    for (int d = 0; d < 2; ++d) {
      const float value = live[static_cast<std::size_t>(i)][d];
      EXPECT_NEAR(from_file[i][d].item<float>(), value, 1e-5);
      EXPECT_NEAR(python[i][d].get<double>(), value, 1e-5);
    }
    EXPECT_GE(live[static_cast<std::size_t>(i)][1], 0.0f);
    EXPECT_LE(live[static_cast<std::size_t>(i)][1], 1.0f);
  }
}

/// A user's SAC: a wider critic, and every hook counted.
class CountingSac : public Sac {
 public:
  using Sac::Sac;
  TwinQ make_critic() const override { return TwinQ(observation_size(), 1, std::vector<int>{48}); }
  std::vector<Eigen::VectorXf> explore(const torch::Tensor& observations) override {
    ++explored;
    return Sac::explore(observations);
  }
  torch::Tensor compute_temperature_loss(const torch::Tensor& log_prob) override {
    ++temperature_losses;
    return Sac::compute_temperature_loss(log_prob);
  }
  torch::Tensor compute_critic_loss(const ReplayBatch& batch, double alpha) override {
    ++critic_losses;
    return Sac::compute_critic_loss(batch, alpha);
  }
  torch::Tensor compute_actor_loss(const ReplayBatch& batch, const SquashedSample& sample,
                                   double alpha) override {
    ++actor_losses;
    return Sac::compute_actor_loss(batch, sample, alpha);
  }
  int explored = 0, temperature_losses = 0, critic_losses = 0, actor_losses = 0;
};

TEST(Sac_Unit, ASubclassesHooksAllRun) {
  CountingSac agent(3, pendulum_actions(), small_config(), 1);
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, AutoReset::kSameStep);
  agent.begin(env, 1);
  while (agent.env_steps() < 300) agent.step(env);
  EXPECT_EQ(agent.explored, 300);
  EXPECT_EQ(agent.critic_losses, 201);  // one per step from step 100 on
  EXPECT_EQ(agent.actor_losses, 201);
  EXPECT_EQ(agent.temperature_losses, 201);
  EXPECT_EQ(agent.updates(), 201);
  // The critic is the subclass's: one layer of 48 on [obs, action].
  const auto first = agent.critic()->named_parameters()["q1.layer0.weight"];
  EXPECT_EQ(first.size(0), 48);
  EXPECT_LT(agent.ent_coef(), 1.0) << "alpha moved toward the target entropy";
}

TEST(Sac_Unit, AResumedRunContinuesExactly) {
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 2, AutoReset::kSameStep);
  Sac agent(3, pendulum_actions(), small_config(), 4);
  agent.begin(env, 4);
  while (agent.env_steps() < 300) agent.step(env);
  const auto dir = scratch("checkpoint");
  agent.save_checkpoint(dir, env);
  while (agent.env_steps() < 400) agent.step(env);

  auto env_copy = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 2, AutoReset::kSameStep);
  Sac copy(3, pendulum_actions(), small_config(), 4);
  copy.load_checkpoint(dir, env_copy);
  while (copy.env_steps() < 400) copy.step(env_copy);
  EXPECT_TRUE(torch::equal(agent.parameters_snapshot(), copy.parameters_snapshot()));
  EXPECT_EQ(agent.ent_coef(), copy.ent_coef());
  EXPECT_EQ(agent.last_stats().critic_loss, copy.last_stats().critic_loss);
}

TEST(Sac_Unit, BadSettingsAndSpacesAreNamed) {
  SacConfig config = small_config();
  config.n_step = 3;
  EXPECT_THROW(Sac(3, pendulum_actions(), config, 0), std::invalid_argument);
  config = small_config();
  config.tau = 0;
  EXPECT_THROW(Sac(3, pendulum_actions(), config, 0), std::invalid_argument);
  EXPECT_THROW(Sac(3, Box(1, -INFINITY, INFINITY), small_config(), 0), std::invalid_argument);
}

TEST(Sac_Learning, SwingsThePendulumUp) {
  set_torch_threads(1);  // LibTorch and OpenBLAS on one thread: no contention under ctest -j2
  SacConfig config;
  config.hidden = {64, 64};
  config.learning_rate = Schedule::constant(1e-3);
  config.total_steps = 12000;
  Sac agent(3, pendulum_actions(), config, 7);
  const double best = testing::best_swing_up(agent, 7, config.total_steps, -200);
  EXPECT_GE(best, -200) << "after " << agent.env_steps() << " env steps";
}

}  // namespace
}  // namespace rl
