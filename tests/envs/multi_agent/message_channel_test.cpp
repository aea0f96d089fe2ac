// The message channel: actions carry a message, the others see it next step.
#include "envs/multi_agent/message_channel.hpp"

#include <gtest/gtest.h>

#include "envs/multi_agent/coop_goal.hpp"
#include "envs/registry.hpp"
#include "rl/multi_agent_env_checker.hpp"

namespace rl {
namespace {

TEST(MessageChannel_Unit, ActionsCarryAMessageTheOthersSeeNextStep) {
  MessageChannel env(make_multi_agent("CoopGoal-v0"), 4);
  EXPECT_EQ(env.action_space().n, 16);
  EXPECT_EQ(env.observation_space().size(), 6 + 1);
  EXPECT_EQ(env.state_space().size(), 6 + 2);
  EXPECT_EQ(env.episode_limit(), 50);
  env.reset(7);
  EXPECT_FLOAT_EQ(env.observations()(0, 6), -1.0f) << "nothing sent yet";
  auto& task = dynamic_cast<CoopGoal&>(env.inner());
  const auto before = task.positions();
  // agent_0: move 1 (down) with message 3; agent_1: move 0 (up) with message 2.
  env.step({1 + 4 * 3, 0 + 4 * 2});
  EXPECT_EQ(env.last_messages(), (std::vector<int>{3, 2}));
  EXPECT_FLOAT_EQ(env.observations()(1, 6), 1.0f) << "agent_1 hears 3 / 3";
  EXPECT_FLOAT_EQ(env.observations()(0, 6), 2.0f / 3) << "agent_0 hears 2 / 3";
  EXPECT_TRUE((env.observations().row(0).head(6) == task.observations().row(0)));
  EXPECT_NE(task.positions(), before);
  EXPECT_FLOAT_EQ(env.global_state()[7], 2.0f / 3);
  EXPECT_THROW(MessageChannel(make_multi_agent("CoopGoal-v0"), 1), std::invalid_argument);
  const auto results = check_multi_agent_env(
      [] { return std::make_unique<MessageChannel>(make_multi_agent("CoopGoal-v0"), 3); }, 1);
  for (const auto& r : results) EXPECT_EQ(r.status, CheckResult::Status::kPass) << r.name;
}

}  // namespace
}  // namespace rl
