// TD3 and DDPG: target policy smoothing and its clipping on hand-computed
// numbers, DDPG as TD3 with its three changes off, a subclass whose every hook
// runs, the exported policy against the live actor, an exact resume, and a
// short learning run on Pendulum-v1.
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

TEST(Td3_Unit, AResumedRunContinuesExactly) {
  auto env = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 2, AutoReset::kSameStep);
  Td3 agent(3, Box(1, -2.0f, 2.0f), small_config(), 4);
  agent.begin(env, 4);
  while (agent.env_steps() < 300) agent.step(env);
  const auto dir = scratch("checkpoint");
  agent.save_checkpoint(dir, env);
  while (agent.env_steps() < 400) agent.step(env);

  auto env_copy = make_vector_env<Eigen::VectorXf>("Pendulum-v1", {}, 2, AutoReset::kSameStep);
  Td3 copy(3, Box(1, -2.0f, 2.0f), small_config(), 4);
  copy.load_checkpoint(dir, env_copy);
  while (copy.env_steps() < 400) copy.step(env_copy);
  EXPECT_TRUE(torch::equal(agent.parameters_snapshot(), copy.parameters_snapshot()));
  EXPECT_EQ(agent.last_stats().critic_loss, copy.last_stats().critic_loss);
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
