// REINFORCE: the returns and the loss on hand-made episodes, one on-policy
// episode per env per update, and a short learning run on CartPole.
#include "agents/policy_gradient/reinforce.hpp"

#include <gtest/gtest.h>

#include "envs/registry.hpp"
#include "tests/support/deterministic_return.hpp"

namespace rl {
namespace {

// Lets a test put episodes in by hand and see the batch built from them.
class InspectableReinforce : public Reinforce {
 public:
  using Reinforce::batch;
  using Reinforce::Reinforce;
  using Reinforce::Trajectory;

  void set_episodes(std::vector<Trajectory> episodes) { trajectories_ = std::move(episodes); }
};

InspectableReinforce::Trajectory episode(std::vector<float> rewards, float tail_value = 0) {
  InspectableReinforce::Trajectory trajectory;
  trajectory.rewards = rewards;
  trajectory.observations.assign(rewards.size() * 4, 0.25f);
  trajectory.actions.assign(rewards.size(), 1.0f);
  trajectory.tail_value = tail_value;
  return trajectory;
}

std::vector<float> values(const torch::Tensor& t) {
  const auto c = t.contiguous();
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

// make_network() overridden: the override's network plays and learns.
class TinyReinforce : public Reinforce {
 public:
  using Reinforce::Reinforce;
  ActorCritic make_network() const override {
    ActorCriticOptions options;
    options.observation_size = observation_size();
    options.num_actions = actions().dims;
    options.hidden = {4};
    return ActorCritic(options);
  }
};

TEST(Reinforce_Unit, AnOverriddenNetworkIsTheOneThatPlaysAndLearns) {
  auto env = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  TinyReinforce agent(4, env.single_action_space(), ReinforceConfig{}, 3);
  EXPECT_EQ(agent.network()->actor_layers()[0]->weight.size(0), 4);
  agent.begin(env, 3);
  const auto before = agent.parameters_snapshot();
  EXPECT_EQ(before.numel(), (4 * 4 + 4 + 4 * 2 + 2) + (4 * 4 + 4 + 4 * 1 + 1))
      << "actor 4-4-2 and critic 4-4-1";
  agent.collect(env);
  agent.learn();
  EXPECT_FALSE(torch::equal(before, agent.parameters_snapshot()));
}

TEST(Reinforce_Unit, ReturnsFromEachStepOrOfTheWholeEpisode) {
  ReinforceConfig config;
  config.gamma = 0.5;
  InspectableReinforce to_go(4, Discrete(2), config, 0);
  to_go.set_episodes({episode({1, 2, 3}), episode({10})});
  // G_2 = 3, G_1 = 2 + 0.5 * 3, G_0 = 1 + 0.5 * 3.5; then the second episode.
  EXPECT_EQ(values(to_go.batch().returns), (std::vector<float>{2.75f, 3.5f, 3.0f, 10.0f}));
  const auto batch = to_go.batch();
  EXPECT_EQ(batch.episodes, 2);
  EXPECT_EQ(batch.observations.sizes(), (torch::IntArrayRef{4, 4}));
  EXPECT_EQ(batch.actions.scalar_type(), torch::kLong);

  config.reward_to_go = false;
  InspectableReinforce whole(4, Discrete(2), config, 0);
  whole.set_episodes({episode({1, 2, 3}), episode({10})});
  EXPECT_EQ(values(whole.batch().returns), (std::vector<float>{2.75f, 2.75f, 2.75f, 10.0f}));
}

TEST(Reinforce_Unit, ATruncatedEpisodeEndsWithTheValueOfItsFinalObservation) {
  ReinforceConfig config;
  config.gamma = 0.5;
  InspectableReinforce agent(4, Discrete(2), config, 0);
  agent.set_episodes({episode({1, 2, 3}, 4.0f)});
  // G_2 = 3 + 0.5 * 4 = 5, G_1 = 2 + 2.5, G_0 = 1 + 2.25.
  EXPECT_EQ(values(agent.batch().returns), (std::vector<float>{3.25f, 4.5f, 5.0f}));
}

TEST(Reinforce_Unit, SumLossIsMinusTheReturnWeightedLogLikelihoodPerEpisode) {
  ReinforceConfig config;
  config.normalize = false;
  config.gamma = 1.0;
  InspectableReinforce agent(4, Discrete(2), config, 0);
  agent.set_episodes({episode({1, 1}), episode({3})});
  const auto batch = agent.batch();
  const auto log_prob = agent.network()->evaluate(batch.observations, batch.actions).log_prob;
  // Returns 2, 1 and 3, summed over each episode's steps, averaged over the 2 episodes.
  const double expected =
      (-(torch::tensor({2.0f, 1.0f, 3.0f}) * log_prob).sum() / 2).item<double>();
  UpdateStats stats;
  EXPECT_NEAR(agent.compute_loss(batch, stats).item<double>(), expected, 1e-5);
  EXPECT_EQ(stats.value_loss, 0.0) << "no critic without a baseline";
}

TEST(Reinforce_Unit, CollectPlaysOneWholeEpisodePerEnv) {
  auto env = make_vector_env<int>("CartPole-v1", {}, 3, AutoReset::kSameStep);
  InspectableReinforce agent(4, env.single_action_space(), ReinforceConfig{}, 5);
  agent.begin(env, 5);
  agent.collect(env);
  ASSERT_EQ(agent.finished_episodes().size(), 3u);
  std::int64_t steps = 0;
  for (const auto& record : agent.finished_episodes()) {
    EXPECT_TRUE(record.terminated) << "a random CartPole policy falls long before 500 steps";
    EXPECT_DOUBLE_EQ(record.episode_return, record.length);
    steps += record.length;
  }
  EXPECT_EQ(agent.env_steps(), steps);
  EXPECT_EQ(agent.batch().returns.size(0), steps);
  EXPECT_EQ(agent.episodes(), 3);
  agent.learn();
  EXPECT_EQ(agent.updates(), 1);
}

TEST(Reinforce_Unit, RejectsBadSettings) {
  auto make = [](void (*change)(ReinforceConfig&)) {
    ReinforceConfig config;
    change(config);
    return Reinforce(4, Discrete(2), config, 0);
  };
  EXPECT_THROW(make([](ReinforceConfig& c) { c.baseline = "mean"; }), std::invalid_argument);
  EXPECT_THROW(make([](ReinforceConfig& c) { c.reduction = "max"; }), std::invalid_argument);
  EXPECT_THROW(make([](ReinforceConfig& c) { c.gamma = 1.5; }), std::invalid_argument);
  EXPECT_THROW(make([](ReinforceConfig& c) { c.hidden.clear(); }), std::invalid_argument);
}

TEST(Reinforce_Learning, BalancesCartPoleWithAFixedSeed) {
  // With a value baseline, 4 episodes per update; stops at a training mean of
  // 450 over 20 episodes, or after 1,600 episodes.
  ReinforceConfig config;
  config.baseline = "value";
  config.reduction = "mean";
  config.orthogonal_init = true;
  config.learning_rate = Schedule::constant(2e-3);
  auto env = make_vector_env<int>("CartPole-v1", {}, 4, AutoReset::kSameStep);
  Reinforce agent(4, env.single_action_space(), config, 2);
  agent.begin(env, 2);
  std::vector<double> returns;
  while (agent.episodes() < 1600 && (returns.size() < 20 || trailing_mean(returns, 20) < 450)) {
    agent.collect(env);
    for (const auto& record : agent.finished_episodes()) returns.push_back(record.episode_return);
    agent.learn();
  }
  EXPECT_GE(testing::deterministic_mean_return<int>(agent, "CartPole-v1", {}, 10), 450.0)
      << "after " << agent.episodes() << " episodes";
}

}  // namespace
}  // namespace rl
