// A tabular agent trained by the training run: progress rows counted in
// episodes, the Q-table file as the saved and evaluated policy, and greedy
// checks whose callback can stop (prune) the run.
#include "agents/training/tabular_trainee.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "agents/tabular/q_learning.hpp"
#include "envs/registry.hpp"
#include "rl/training_run.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/summary_warnings.hpp"

namespace rl {
namespace {

TabularConfig tuned_deterministic() {
  TabularConfig config;
  config.epsilon = Schedule::exponential(1.0, 0.01, 0.99, "episode");
  config.tie_break = "random";
  return config;
}

TabularTrainee::EnvMaker deterministic_lake() {
  return [] { return make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}}); };
}

bool at_goal(int state) { return state == 15; }

RunSetup setup_in(const std::string& name) {
  RunSetup setup;
  setup.app = "tabular_trainee_test";
  setup.title = "FrozenLake-v1 deterministic";
  setup.run_dir = testing::scratch_path("tabular_trainee_test", name);
  std::filesystem::create_directories(setup.run_dir);
  setup.seed = 3;
  setup.quiet = true;
  return setup;
}

TEST(TabularTrainee_Learning, SolvesTheDeterministicLakeAndShipsTheQTable) {
  QLearning agent(16, 4, tuned_deterministic(), /*seed=*/3);
  TabularTrainee trainee(agent, deterministic_lake(), /*episodes=*/1000, at_goal);
  TrainingRunConfig config;
  config.eval_episodes = 200;
  config.log_every = 100;  // episodes: the run counts episodes
  const RunSetup setup = setup_in("solve");
  std::vector<double> logged_episodes;
  RunCallbacks callbacks;
  callbacks.on_finish = [&](nlohmann::json&, const RunHistory* history) {
    ASSERT_NE(history, nullptr);
    logged_episodes = history->progress.column("episodes");
  };
  const auto summary = TrainingRun(setup, config, callbacks).train(trainee);

  EXPECT_EQ(summary["eval_mean_return"].get<double>(), 1.0);
  EXPECT_EQ(trainee.last_success_rate(), 1.0);
  EXPECT_EQ(summary["episodes"].get<int>(), 1000);
  EXPECT_EQ(summary["env_steps"].get<std::int64_t>(), agent.steps_done());
  ASSERT_EQ(logged_episodes.size(), 10u);  // one row every 100 episodes
  EXPECT_EQ(logged_episodes.front(), 100);
  EXPECT_EQ(logged_episodes.back(), 1000);
  EXPECT_EQ(trainee.interval_td_errors().size(), 10u);
  ASSERT_TRUE(std::filesystem::exists(setup.run_dir / "q_table.csv"));

  // The saved file is the policy: a fresh agent evaluates it the same.
  QLearning fresh(16, 4, tuned_deterministic(), /*seed=*/9);
  TabularTrainee reader(fresh, deterministic_lake(), 1, at_goal);
  const auto again = TrainingRun(setup_in("evaluate"), config)
                         .evaluate_only(reader, setup.run_dir / "q_table.csv");
  EXPECT_EQ(again["eval_mean_return"].get<double>(), 1.0);
  EXPECT_EQ(fresh.q_table(), agent.q_table());
}

TEST(TabularTrainee_Learning, ACheckCallbackPrunesTheRun) {
  QLearning agent(16, 4, tuned_deterministic(), /*seed=*/3);
  TabularTrainee trainee(agent, deterministic_lake(), /*episodes=*/1000, at_goal);
  TrainingRunConfig config;
  config.eval_episodes = 20;
  // A check every 300 env steps or more, whatever training returns are.
  config.check.episodes = 5;
  config.check.solved_return = 1.0;
  config.check.trigger_margin = 1.0;
  config.check.min_gap = 300;
  std::vector<std::int64_t> checked_at;
  RunCallbacks callbacks;
  callbacks.on_check = [&](double mean, std::int64_t env_steps) {
    EXPECT_GE(mean, 0.0);
    EXPECT_LE(mean, 1.0);
    checked_at.push_back(env_steps);
    return checked_at.size() < 3;  // prune at the third check
  };
  const auto summary = TrainingRun(setup_in("prune"), config, callbacks).train(trainee);
  ASSERT_EQ(checked_at.size(), 3u);
  EXPECT_TRUE(summary["pruned"].get<bool>());
  EXPECT_LT(summary["episodes"].get<int>(), 1000);
  EXPECT_GE(checked_at[1] - checked_at[0], 300);
}

/// Q-learning whose bootstrap value turns NaN from its 300th step on, as a
/// NaN reward of a user's env would make it.
class PoisonedQLearning : public QLearning {
 public:
  using QLearning::QLearning;
  std::int64_t poisoned_from = 300;

 protected:
  double next_value(int next_state, int next_action) const override {
    return steps_done() >= poisoned_from ? std::nan("")
                                         : QLearning::next_value(next_state, next_action);
  }
};

TEST(TabularTrainee_Unit, ANanTdErrorStopsTheRunAtItsEpisodeNotAtTheNextRow) {
  PoisonedQLearning agent(16, 4, tuned_deterministic(), /*seed=*/3);
  TabularTrainee trainee(agent, deterministic_lake(), /*episodes=*/1000, at_goal);
  TrainingRunConfig config;
  config.eval_episodes = 10;
  config.log_every = 500;  // episodes: far more than the poisoned step takes
  const auto summary = TrainingRun(setup_in("nan"), config).train(trainee);
  const std::string message = testing::warning_message(summary, "non_finite");
  EXPECT_NE(message.find("max_td_error became nan"), std::string::npos)
      << summary["warnings"].dump(2);
  // It stops within the episode that made the NaN: a few steps past it.
  const auto steps = summary["env_steps"].get<std::int64_t>();
  EXPECT_GT(steps, agent.poisoned_from);
  EXPECT_LE(steps, agent.poisoned_from + 100) << "FrozenLake's episodes end within 100 steps";
  EXPECT_LT(summary["episodes"].get<int>(), 500) << "stopped before the first row";
  EXPECT_TRUE(std::isfinite(summary["eval_mean_return"].get<double>()));
}

TEST(TabularTrainee_Unit, HasNoCheckpoints) {
  QLearning agent(16, 4, tuned_deterministic(), 0);
  TabularTrainee trainee(agent, deterministic_lake(), 10, at_goal);
  EXPECT_THROW(trainee.save_checkpoint("unused", {}), std::invalid_argument);
  EXPECT_THROW(trainee.load_checkpoint("unused"), std::invalid_argument);
  EXPECT_THROW(TabularTrainee(agent, deterministic_lake(), 0, at_goal), std::invalid_argument);
}

}  // namespace
}  // namespace rl
