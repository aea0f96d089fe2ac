// The off-policy base: the update cadence over several envs, what reaches the
// replay buffer (discrete and continuous actions), and a checkpoint that
// continues exactly where the run stopped, driven through minimal subclasses.
#include "agents/off_policy_agent.hpp"

#include <gtest/gtest.h>

#include <istream>
#include <ostream>
#include <tuple>

#include "envs/registry.hpp"
#include "rl/checkpoint_folder.hpp"
#include "rl/files.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

/// Pushes left every step and records the env step of every update.
class CountingAgent : public OffPolicyAgent<int> {
 public:
  explicit CountingAgent(OffPolicyConfig config)
      : OffPolicyAgent({4}, ActionSpec::discrete(), config, 0, "counting") {}

  std::vector<int> explore(const torch::Tensor& observations) override {
    return std::vector<int>(static_cast<std::size_t>(observations.size(0)), 0);
  }
  double update() override {
    update_steps.push_back(env_steps());
    count_update();
    return 0.0;
  }
  void after_updates() override { ++after_update_calls; }

  std::vector<std::int64_t> update_steps;
  int after_update_calls = 0;
  int prepared = 0;

 protected:
  void prepare(const VectorEnv<int>&) override { ++prepared; }
  void save_learner(const std::filesystem::path&, std::ostream& state) const override {
    state << after_update_calls << ' ';
  }
  void load_learner(const std::filesystem::path&, std::istream& state) override {
    state >> after_update_calls;
  }
};

OffPolicyConfig cadence(std::int64_t learning_starts, int train_freq, int gradient_steps) {
  OffPolicyConfig config;
  config.learning_starts = learning_starts;
  config.train_freq = train_freq;
  config.gradient_steps = gradient_steps;
  config.buffer_size = 1000;
  return config;
}

TEST(OffPolicyAgent_Unit, UpdatesFollowTrainFreqInEnvStepsOverAllEnvs) {
  CountingAgent agent(cadence(/*learning_starts=*/10, /*train_freq=*/3, /*gradient_steps=*/2));
  auto envs = make_vector_env<int>("CartPole-v1", {}, 4, AutoReset::kSameStep);
  agent.begin(envs, 1);
  for (int i = 0; i < 5; ++i) agent.step(envs);
  // Rounds are due at env steps 10, 13, 16, 19 (and 22 after): the vector
  // steps reach 12 (one round), 16 (two), 20 (one), two updates a round.
  EXPECT_EQ(agent.update_steps, (std::vector<std::int64_t>{12, 12, 16, 16, 16, 16, 20, 20}));
  EXPECT_EQ(agent.updates(), 8);
  EXPECT_EQ(agent.env_steps(), 20);
  EXPECT_EQ(agent.after_update_calls, 5);
  EXPECT_EQ(agent.prepared, 1);
  EXPECT_EQ(agent.replay().size(), 20);  // one transition per env step with n_step 1
}

TEST(OffPolicyAgent_Unit, NStepHoldsTransitionsUntilTheyAreComplete) {
  OffPolicyConfig config = cadence(1000, 1, 1);
  config.n_step = 3;
  CountingAgent agent(config);
  auto envs = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
  agent.begin(envs, 3);
  agent.step(envs);
  agent.step(envs);
  EXPECT_EQ(agent.replay().size(), 0);  // CartPole lasts longer than two steps
  agent.step(envs);
  EXPECT_EQ(agent.replay().size(), 2);
}

TEST(OffPolicyAgent_Unit, StepBeforeBeginIsAnError) {
  CountingAgent agent(cadence(0, 1, 1));
  auto envs = make_vector_env<int>("CartPole-v1", {}, 1, AutoReset::kSameStep);
  EXPECT_THROW(agent.step(envs), std::logic_error);
}

TEST(OffPolicyAgent_Unit, CheckpointContinuesAsIfNeverStopped) {
  const auto dir = testing::scratch_path("off_policy_agent_test", "checkpoint");
  auto run = [&](bool stop_halfway) {
    CountingAgent agent(cadence(4, 2, 1));
    auto envs = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
    agent.begin(envs, 5);
    for (int i = 0; i < 6; ++i) agent.step(envs);
    if (stop_halfway) {
      agent.save_checkpoint(dir, envs);
      CountingAgent resumed(cadence(4, 2, 1));
      auto fresh_envs = make_vector_env<int>("CartPole-v1", {}, 2, AutoReset::kSameStep);
      resumed.load_checkpoint(dir, fresh_envs);
      EXPECT_EQ(resumed.after_update_calls, agent.after_update_calls);  // the learner's line
      for (int i = 0; i < 30; ++i) resumed.step(fresh_envs);
      return std::make_tuple(resumed.updates(), resumed.env_steps(), resumed.replay().size(),
                             fresh_envs.observations());
    }
    for (int i = 0; i < 30; ++i) agent.step(envs);
    return std::make_tuple(agent.updates(), agent.env_steps(), agent.replay().size(),
                           envs.observations());
  };
  const auto straight = run(false);
  const auto resumed = run(true);
  EXPECT_EQ(std::get<0>(resumed), std::get<0>(straight));
  EXPECT_EQ(std::get<1>(resumed), std::get<1>(straight));
  EXPECT_EQ(std::get<2>(resumed), std::get<2>(straight));
  EXPECT_TRUE(std::get<3>(resumed).isApprox(std::get<3>(straight), 0.0f));
}

TEST(OffPolicyAgent_Unit, ACheckpointOfAnotherAgentIsRefusedByName) {
  const auto dir = testing::scratch_path("off_policy_agent_test", "named");
  CountingAgent agent(cadence(0, 1, 1));
  auto envs = make_vector_env<int>("CartPole-v1", {}, 1, AutoReset::kSameStep);
  agent.begin(envs, 0);
  agent.step(envs);
  agent.save_checkpoint(dir, envs);
  // The same checkpoint with the tag another agent's would carry, written whole
  // (with its manifest), as that agent would write it.
  const auto text = read_text_file(dir / "state.txt");
  write_checkpoint_folder(dir, [&](const std::filesystem::path& folder) {
    std::filesystem::copy(dir, folder, std::filesystem::copy_options::recursive);
    write_file_atomically(folder / "state.txt",
                          "dqn" + text.substr(std::string("counting").size()));
  });
  CountingAgent other(cadence(0, 1, 1));
  try {
    other.load_checkpoint(dir, envs);
    FAIL() << "a dqn checkpoint loaded into a counting agent";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("not a counting checkpoint"), std::string::npos)
        << error.what();
  }
}

/// Continuous actions: full throttle on both engines.
class ContinuousAgent : public OffPolicyAgent<Eigen::VectorXf> {
 public:
  explicit ContinuousAgent(OffPolicyConfig config)
      : OffPolicyAgent({8}, ActionSpec::continuous(2), config, 0, "continuous") {}
  std::vector<Eigen::VectorXf> explore(const torch::Tensor& observations) override {
    return std::vector<Eigen::VectorXf>(static_cast<std::size_t>(observations.size(0)),
                                        Eigen::VectorXf::Constant(2, 0.75f));
  }
  double update() override {
    count_update();
    return 0.0;
  }

 protected:
  void prepare(const VectorEnv<Eigen::VectorXf>&) override {}
  void save_learner(const std::filesystem::path&, std::ostream&) const override {}
  void load_learner(const std::filesystem::path&, std::istream&) override {}
};

TEST(OffPolicyAgent_Unit, StoresContinuousActions) {
  ContinuousAgent agent(cadence(0, 1, 1));
  auto envs = make_vector_env<Eigen::VectorXf>("LunarLander-v3", {{"continuous", "true"}}, 2,
                                               AutoReset::kSameStep);
  agent.begin(envs, 0);
  for (int i = 0; i < 3; ++i) agent.step(envs);
  ASSERT_EQ(agent.replay().size(), 6);
  const ReplayBatch batch = agent.replay().sample(4);
  EXPECT_TRUE(torch::allclose(batch.actions, torch::full({4, 2}, 0.75f)));
  EXPECT_EQ(agent.updates(), 6);
}

TEST(OffPolicyAgent_Unit, NStepWithContinuousActionsIsRefused) {
  OffPolicyConfig config = cadence(0, 1, 1);
  config.n_step = 2;
  EXPECT_THROW(ContinuousAgent{config}, std::invalid_argument);
}

TEST(OffPolicyAgent_Unit, ConfigRefusesBadCadence) {
  EXPECT_THROW(cadence(-1, 1, 1).validate(), std::invalid_argument);
  EXPECT_THROW(cadence(0, 0, 1).validate(), std::invalid_argument);
  EXPECT_THROW(cadence(0, 1, -1).validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rl
