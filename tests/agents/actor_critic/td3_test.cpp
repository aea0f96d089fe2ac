// TD3 and DDPG: target policy smoothing and its clipping on hand-computed
// numbers, DDPG as TD3 with its three changes off, a subclass whose every hook
// runs, the exported policy against the live actor, Ornstein-Uhlenbeck noise
// (one step by hand, held over steps, reset per episode), parameter noise
// (adapted toward its target), an exact resume with each noise, and a short learning run on
// Pendulum-v1.
#include "agents/actor_critic/td3.hpp"

#include <gtest/gtest.h>
#include <torch/script.h>

#include <cmath>
#include <filesystem>

#include "agents/torch_runtime.hpp"
#include "envs/registry.hpp"
#include "rl/evaluation.hpp"
#include "rl/stats.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/swing_up.hpp"

namespace rl {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return testing::scratch_path("td3_test", name); }

TEST(Td3Math_Unit, TargetActionsGetClippedNoiseAndStayInTheBox) {
  const auto actions = torch::tensor({{0.0f, 0.9f, -0.5f, 0.2f}});
  const auto noise = torch::tensor({{1.0f, 1.0f, -4.0f, 0.5f}});
  // sigma 0.2: noise 0.2, 0.2, -0.8 (clipped to -0.5), 0.1; sums 0.2, 1.1
  // (clipped to 1), -1.0, 0.3.
  const auto smoothed = smoothed_target_actions(actions, noise, 0.2, 0.5);
  const std::vector<float> expected{0.2f, 1.0f, -1.0f, 0.3f};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(smoothed[0][i].item<float>(), expected[i], 1e-6) << i;
  // No noise, no change.
  EXPECT_TRUE(torch::equal(smoothed_target_actions(actions, noise, 0.0, 0.5), actions));
}

TEST(Td3Math_Unit, DdpgIsTd3WithItsThreeChangesOff) {
  const Td3Config ddpg = ddpg_config();
  EXPECT_FALSE(ddpg.twin_critics);
  EXPECT_EQ(ddpg.policy_delay, 1);
  EXPECT_EQ(ddpg.target_policy_noise, 0.0);
  Td3 agent(3, Box(1, -2.0f, 2.0f), ddpg, 0);
  EXPECT_FALSE(agent.critic()->twin());
  const auto obs = torch::randn({5, 3}), act = torch::rand({5, 1});
  const auto [q1, q2] = agent.critic()->forward(obs, act);
  EXPECT_TRUE(torch::equal(q1, q2)) << "one critic stands for both";
  EXPECT_TRUE(torch::equal(agent.critic()->min_q(obs, act), q1));
}

Td3Config small_config() {
  Td3Config config;
  config.hidden = {32, 32};
  config.batch_size = 32;
  config.learning_starts = 100;
  config.buffer_size = 5000;
  config.total_steps = 1000;
  return config;
}

/// A user's TD3: a narrower actor, and every hook counted.
class CountingTd3 : public Td3 {
 public:
  using Td3::Td3;
  DeterministicActor make_actor() const override {
    return DeterministicActor(observation_size(), 1, std::vector<int>{16});
  }
  std::vector<Eigen::VectorXf> explore(const torch::Tensor& observations) override {
    ++explored;
    return Td3::explore(observations);
  }
  torch::Tensor compute_critic_loss(const ReplayBatch& batch) override {
    ++critic_losses;
    return Td3::compute_critic_loss(batch);
  }
  torch::Tensor compute_actor_loss(const ReplayBatch& batch) override {
    ++actor_losses;
    return Td3::compute_actor_loss(batch);
  }
  int explored = 0, critic_losses = 0, actor_losses = 0;
};

TEST(Td3_Unit, ASubclassesHooksRunAndTheActorWaitsForTheCritic) {
  CountingTd3 agent(3, Box(1, -2.0f, 2.0f), small_config(), 1);
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 1, AutoReset::kSameStep);
  agent.begin(env, 1);
  while (agent.env_steps() < 300) agent.step(env);
  EXPECT_EQ(agent.explored, 300);
  EXPECT_EQ(agent.critic_losses, 201);  // one per step from step 100 on
  EXPECT_EQ(agent.actor_losses, 100);   // every 2nd
  EXPECT_EQ(agent.actor()->named_parameters()["network.layer0.weight"].size(0), 16);
  // The export writes out the subclass's actor, which acts as the file does.
  const auto path = scratch("policy.pt");
  agent.export_policy(path);
  const auto obs = torch::randn({8, 3}) * 2;
  const auto live = agent.act_deterministic(obs);
  const auto from_file = torch::jit::load(path.string()).forward({obs}).toTensor();
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(from_file[i][0].item<float>(), live[static_cast<std::size_t>(i)][0], 1e-5);
    EXPECT_LE(std::abs(live[static_cast<std::size_t>(i)][0]), 2.0f);
  }
}

class Td3Resume_Unit : public ::testing::TestWithParam<const char*> {};

TEST_P(Td3Resume_Unit, AResumedRunContinuesExactly) {
  Td3Config config = small_config();
  config.action_noise_type = GetParam();  // the Ornstein-Uhlenbeck state is in the checkpoint
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 2, AutoReset::kSameStep);
  Td3 agent(3, Box(1, -2.0f, 2.0f), config, 4);
  agent.begin(env, 4);
  while (agent.env_steps() < 300) agent.step(env);
  const auto dir = scratch(std::string("checkpoint_") + GetParam());
  agent.save_checkpoint(dir, env);
  while (agent.env_steps() < 400) agent.step(env);

  auto env_copy = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 2, AutoReset::kSameStep);
  Td3 copy(3, Box(1, -2.0f, 2.0f), config, 4);
  copy.load_checkpoint(dir, env_copy);
  while (copy.env_steps() < 400) copy.step(env_copy);
  EXPECT_TRUE(torch::equal(agent.parameters_snapshot(), copy.parameters_snapshot()));
  EXPECT_EQ(agent.last_stats().critic_loss, copy.last_stats().critic_loss);
}
INSTANTIATE_TEST_SUITE_P(Noise, Td3Resume_Unit,
                         ::testing::Values("normal", "ornstein_uhlenbeck", "parameter"));

TEST(Td3Math_Unit, OrnsteinUhlenbeckNoiseRevertsAndDiffuses) {
  // 0.5 - 0.15 x 0.01 x 0.5 + 0.5 x sqrt(0.01) x 1 = 0.54925; from 0 with a
  // draw of -2: -0.5 x 0.1 x 2 = -0.1.
  const auto next = ornstein_uhlenbeck_step(torch::tensor({{0.5f, 0.0f}}),
                                            torch::tensor({{1.0f, -2.0f}}), 0.5, 0.15, 0.01);
  EXPECT_NEAR(next[0][0].item<double>(), 0.54925, 1e-6);
  EXPECT_NEAR(next[0][1].item<double>(), -0.1, 1e-6);
}

/// The exploration noise the agent added on its last steps, in [-1, 1] units.
class NoiseProbe : public Td3 {
 public:
  using Td3::Td3;
  std::vector<Eigen::VectorXf> explore(const torch::Tensor& observations) override {
    auto actions = Td3::explore(observations);
    if (env_steps() >= config_.learning_starts) {
      torch::NoGradGuard no_grad;
      const auto unit = actions_.to_unit(torch::from_blob(actions[0].data(), {1, 1}).clone());
      noises.push_back((unit - actor_->forward(observations)).item<double>());
    }
    return actions;
  }
  std::vector<double> noises;
};

TEST(Td3_Unit, ParameterNoiseAdaptsItsScaleTowardTheTargetDistance) {
  Td3Config config = small_config();
  config.action_noise_type = "parameter";
  config.action_noise = 0.2;
  config.learning_starts = 0;
  config.train_freq = 1000000;  // the actor stays as it started
  NoiseProbe agent(2, Box(1, -1.0f, 1.0f), config, 5);
  auto env =
      make_vector_env<Eigen::VectorXf>("MountainCarContinuous-v0", {}, 1, AutoReset::kSameStep);
  agent.begin(env, 5);
  EXPECT_EQ(agent.parameter_noise_scale(), 0.2);
  while (agent.env_steps() < 3000) agent.step(env);  // 60 adaptations, 3 perturbations
  EXPECT_NE(agent.parameter_noise_scale(), 0.2);
  double squares = 0;
  for (double noise : agent.noises) squares += noise * noise;
  const double rms = std::sqrt(squares / static_cast<double>(agent.noises.size()));
  EXPECT_GT(rms, 0.2 / 4) << "the perturbed actor acts differently";
  EXPECT_LT(rms, 0.2 * 4) << "but by about the target distance";
  // The perturbation holds within an episode: the same observation, the same action.
  const auto observation = torch::tensor({{-0.5f, 0.01f}});
  EXPECT_EQ(agent.explore(observation)[0][0], agent.explore(observation)[0][0]);
}

double lag_one_correlation(const std::vector<double>& x) {
  double mean = 0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  double lagged = 0, variance = 0;
  for (std::size_t t = 0; t + 1 < x.size(); ++t) lagged += (x[t] - mean) * (x[t + 1] - mean);
  for (double v : x) variance += (v - mean) * (v - mean);
  return lagged / variance;
}

TEST(Td3_Unit, OrnsteinUhlenbeckNoiseIsHeldOverStepsAndResetPerEpisode) {
  // MountainCarContinuous's policy starts near 0 with actions in [-1, 1], so
  // the noise is seldom clipped; learning_starts past the run keeps the actor fixed.
  for (const char* type : {"normal", "ornstein_uhlenbeck"}) {
    Td3Config config = small_config();
    config.action_noise_type = type;
    config.action_noise = 0.05;
    config.learning_starts = 0;
    config.train_freq = 1000000;
    NoiseProbe agent(2, Box(1, -1.0f, 1.0f), config, 3);
    auto env =
        make_vector_env<Eigen::VectorXf>("MountainCarContinuous-v0", {}, 1, AutoReset::kSameStep);
    agent.begin(env, 3);
    while (agent.env_steps() < 400) agent.step(env);
    const double correlation = lag_one_correlation(agent.noises);
    if (std::string(type) == "normal") {
      EXPECT_LT(std::abs(correlation), 0.2) << type;
    } else {
      EXPECT_GT(correlation, 0.9) << type;
      // After an episode's end the walk starts again from 0: one step of it.
      agent.on_episode_end(0);
      agent.noises.clear();
      agent.step(env);
      EXPECT_LT(std::abs(agent.noises[0]), 0.05 * 0.1 * 4) << "within four sigma sqrt(dt)";
    }
  }
}

TEST(Td3_Learning, SwingsThePendulumUp) {
  set_torch_threads(1);  // LibTorch and OpenBLAS on one thread: no contention under ctest -j2
  Td3Config config;
  config.hidden = {64, 64};
  config.gamma = 0.98;
  config.total_steps = 12000;
  Td3 agent(3, Box(1, -2.0f, 2.0f), config, 7);
  const double best = testing::best_swing_up(agent, 7, config.total_steps, -200);
  EXPECT_GE(best, -200) << "after " << agent.env_steps() << " env steps";
}

}  // namespace
}  // namespace rl
