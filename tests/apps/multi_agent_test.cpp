// multi_agent as a user runs it: the team against individual rewards, the
// files of every training run, and one-line errors for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/app_process.hpp"
#include "tests/support/scratch.hpp"

namespace {
namespace fs = std::filesystem;
using rl::testing::read_json;
using rl::testing::run_command;

const std::string kMultiAgent = MULTI_AGENT_BIN;

TEST(MultiAgent_App, TeamRewardCoordinatesWhereIndividualRewardsDoNot) {
  const fs::path dir = rl::testing::scratch_path("multi_agent_test", "compare");
  fs::remove_all(dir);
  const auto result = run_command(kMultiAgent +
                                  " --kw size=4 --set seeds=2 --set episodes=6000"
                                  " --set eval_episodes=200 --seed 1 --out " +
                                  dir.string());
  ASSERT_EQ(result.status, 0) << result.output;
  for (const char* file :
       {"config.yaml", "summary.json", "learning.png", "team/seed-1/q_tables.txt",
        "team/seed-2/progress.csv", "individual/seed-1/summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_GE(summary["team_together_iqm"].get<double>(), 0.95);
  EXPECT_LT(summary["individual_together_iqm"].get<double>(),
            summary["team_together_iqm"].get<double>() - 0.2);
  EXPECT_EQ(summary["conditions"]["team"]["together"]["seeds"].size(), 2u);
  EXPECT_FALSE(summary["finding"].get<std::string>().empty());
}

TEST(MultiAgent_App, AMessageChannelIsUsedAndHelpsTheAgentThatCannotSee) {
  const fs::path dir = rl::testing::scratch_path("multi_agent_test", "communication");
  fs::remove_all(dir);
  const auto result =
      run_command(kMultiAgent +
                  " --config communication --kw size=4 --set seeds=2 --set episodes=20000"
                  " --set eval_episodes=200 --seed 1 --out " +
                  dir.string());
  ASSERT_EQ(result.status, 0) << result.output;
  const auto summary = read_json(dir / "summary.json");
  EXPECT_GT(summary["channel_together_iqm"].get<double>(),
            summary["no_channel_together_iqm"].get<double>() + 0.1);
  // The messages say something about where the goal is from the listener:
  // well above what the same messages shuffled among the steps would.
  const auto& channel = summary["conditions"]["channel"];
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GT(channel["message_bits"][k].get<double>(),
              2 * channel["shuffled_message_bits"][k].get<double>());
  }
  EXPECT_FALSE(summary["conditions"]["no_channel"].contains("message_bits"));
}

TEST(MultiAgent_App, BadInputIsAOneLineError) {
  const fs::path dir = rl::testing::scratch_path("multi_agent_test", "bad");
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {" --kw reward=team", "env_kwargs.reward"},
           {" --kw partial=true", "env_kwargs.partial"},
           {" --set compare=talk", "compare"},
           {" --env Foraging-8x8-2p-2f-v3", "CoopGoal-v0"},
           {" --set seeds=0", "seeds"},
           {" --kw size=1", "size"}}) {
    const auto result = run_command(kMultiAgent + arguments + " --out " + dir.string());
    EXPECT_NE(result.status, 0) << arguments;
    EXPECT_NE(result.output.find(message), std::string::npos) << arguments << ": " << result.output;
    EXPECT_EQ(result.output.find("multi_agent: "), 0u) << result.output;
  }
}

}  // namespace
