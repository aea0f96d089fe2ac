// Diagnostics as a user meets them: a broken config is told what went wrong,
// at which step and which key to change, in summary.json, on the console and
// in TensorBoard; a shipped tuned config is told nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "rl/files.hpp"
#include "tests/support/app_process.hpp"
#include "tests/support/scratch.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using rl::testing::read_json;
using rl::testing::run_command;

const std::string kCartPoleDqn = CARTPOLE_DQN_BIN;
const std::string kLunarLander = LUNAR_LANDER_BIN;
const std::string kContinuousControl = CONTINUOUS_CONTROL_BIN;

/// A run of `command` into a fresh folder: where, what it printed, and its
/// warnings (none if it failed, which fails the test).
struct TrainedRun {
  fs::path dir;
  std::string output;
  json summary = json::object();
  json warnings = json::array();
};
TrainedRun train(const std::string& name, const std::string& command) {
  TrainedRun run{rl::testing::scratch_path("diagnostics_test", name), ""};
  fs::remove_all(run.dir);
  const auto result = run_command(command + " --out " + run.dir.string());
  EXPECT_EQ(result.status, 0) << result.output;
  run.output = result.output;
  if (result.status == 0) {
    run.summary = read_json(run.dir / "summary.json");
    run.warnings = run.summary["warnings"];
  }
  return run;
}

/// The warning with `code`, if the run gave one.
std::optional<json> warning(const TrainedRun& run, const std::string& code) {
  for (const auto& w : run.warnings) {
    if (w["code"] == code) return w;
  }
  return std::nullopt;
}

std::string message_of(const std::optional<json>& warning) {
  return warning ? (*warning)["message"].get<std::string>() : "";
}

/// The TensorBoard event file of a run folder holds `text`.
bool tensorboard_holds(const fs::path& dir, const std::string& text) {
  for (const auto& file : fs::directory_iterator(dir / "tensorboard")) {
    if (rl::read_text_file(file.path()).find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(Diagnostics_App, PpoWithAHugeLearningRateIsToldItsEntropyCollapsed) {
  const TrainedRun run = train("ppo_lr", kLunarLander +
                                             " --config ppo_cartpole --set learning_rate=0.5"
                                             " --set total_steps=20000 --set eval_episodes=5");
  const auto collapsed = warning(run, "entropy_collapsed");
  ASSERT_TRUE(collapsed) << run.warnings.dump(2);
  const int step = (*collapsed)["step"].get<int>();
  EXPECT_GT(step, 0);
  EXPECT_NE(message_of(collapsed).find("learning_rate"), std::string::npos);
  // The run ended far from 475, and says what to change first.
  EXPECT_NE(message_of(warning(run, "budget_far_from_target")).find("entropy_collapsed"),
            std::string::npos)
      << run.warnings.dump(2);
  // As it happened on the console, and as text in TensorBoard.
  EXPECT_NE(run.output.find("warning (step " + std::to_string(step)), std::string::npos)
      << run.output;
  EXPECT_TRUE(tensorboard_holds(run.dir, "diagnostics/entropy_collapsed"));
}

TEST(Diagnostics_App, PpoWithoutClippingIsToldItsStepsAreTooBig) {
  const TrainedRun run =
      train("ppo_unclipped", kLunarLander +
                                 " --config ppo_cartpole --set clip_range=10"
                                 " --set learning_rate=0.01 --set total_steps=10000"
                                 " --set eval_episodes=5");
  const auto big = warning(run, "steps_too_big");
  ASSERT_TRUE(big) << run.warnings.dump(2);
  EXPECT_GT((*big)["step"].get<int>(), 0);
  EXPECT_NE(message_of(big).find("clip_range"), std::string::npos) << message_of(big);
  EXPECT_NE(message_of(big).find("n_epochs"), std::string::npos) << message_of(big);
}

TEST(Diagnostics_App, PpoOnRewardsTimesAThousandIsToldToScaleThemDown) {
  const TrainedRun run =
      train("ppo_reward_scale", kLunarLander +
                                    " --config ppo_cartpole --set reward_scale=1000"
                                    " --set total_steps=20000 --set eval_episodes=5");
  const auto scale = warning(run, "returns_scale");
  ASSERT_TRUE(scale) << run.warnings.dump(2);
  EXPECT_GT((*scale)["step"].get<int>(), 0);
  EXPECT_NE(message_of(scale).find("reward_scale"), std::string::npos) << message_of(scale);
  // The critic's huge gradient, clipped with the actor's, starves the actor.
  const auto clipped = warning(run, "gradients_always_clipped");
  ASSERT_TRUE(clipped) << run.warnings.dump(2);
  EXPECT_GT((*clipped)["step"].get<int>(), 0);
  EXPECT_NE(message_of(clipped).find("max_grad_norm"), std::string::npos) << message_of(clipped);
}

TEST(Diagnostics_App, PpoWithoutAValueLossIsToldItsCriticIsNotLearning) {
  const TrainedRun run = train("ppo_vf0", kLunarLander +
                                              " --config ppo_cartpole --set vf_coef=0"
                                              " --set total_steps=20000 --set eval_episodes=5");
  const auto critic = warning(run, "critic_not_learning");
  ASSERT_TRUE(critic) << run.warnings.dump(2);
  EXPECT_GT((*critic)["step"].get<int>(), 0);
  EXPECT_NE(message_of(critic).find("vf_coef"), std::string::npos) << message_of(critic);
}

TEST(Diagnostics_App, PpoThatCannotMoveIsToldItsReturnsAreFlat) {
  const TrainedRun run = train("ppo_flat", kLunarLander +
                                               " --config ppo_cartpole --set learning_rate=1e-7"
                                               " --set total_steps=20000 --set eval_episodes=5");
  const auto flat = warning(run, "no_progress");
  ASSERT_TRUE(flat) << run.warnings.dump(2);
  const int step = (*flat)["step"].get<int>();
  EXPECT_GT(step, 10000);  // the start of the run's last 30 %
  EXPECT_LT(step, 20000);
  EXPECT_NE(message_of(flat).find("total_steps"), std::string::npos) << message_of(flat);
  // Its critic learns nothing either, and that warning names the key too.
  EXPECT_NE(message_of(warning(run, "critic_not_learning")).find("learning_rate"),
            std::string::npos)
      << run.warnings.dump(2);
}

TEST(Diagnostics_App, DqnWithAShortBudgetAndAnEarlyStartIsToldBoth) {
  // 5,000 steps end halfway down the 10,000-step epsilon schedule.
  const TrainedRun run = train(
      "dqn_short",
      kCartPoleDqn + " --set learning_starts=10 --set total_steps=5000 --set eval_episodes=5");
  const auto exploring = warning(run, "exploration_left_high");
  ASSERT_TRUE(exploring) << run.warnings.dump(2);
  EXPECT_EQ((*exploring)["step"].get<int>(), run.summary["env_steps"].get<int>());
  EXPECT_NE(message_of(exploring).find("epsilon.end"), std::string::npos);
  EXPECT_NE(message_of(warning(run, "learning_starts_too_early")).find("learning_starts"),
            std::string::npos)
      << run.warnings.dump(2);
}

TEST(Diagnostics_App, DqnWithAHugeLearningRateIsToldItsQValuesOverestimate) {
  const TrainedRun run = train("dqn_lr", kCartPoleDqn +
                                             " --set learning_rate=0.5 --set total_steps=20000"
                                             " --set eval_episodes=5");
  const auto over = warning(run, "q_overestimation");
  ASSERT_TRUE(over) << run.warnings.dump(2);
  EXPECT_GT((*over)["step"].get<int>(), 0);
  EXPECT_NE(message_of(over).find("learning_rate"), std::string::npos);
}

TEST(Diagnostics_App, DqnBootstrappingOnItselfIsToldItsLossGrows) {
  // No discount and a target network copied at every update: nothing holds
  // the Q-values down.
  const TrainedRun run =
      train("dqn_diverging", kCartPoleDqn +
                                 " --set gamma=1 --set target_update_interval=1"
                                 " --set total_steps=10000 --set eval_episodes=3");
  const auto growing = warning(run, "loss_growing");
  ASSERT_TRUE(growing) << run.warnings.dump(2);
  EXPECT_GT((*growing)["step"].get<int>(), 0);
  EXPECT_NE(message_of(growing).find("target_update_interval"), std::string::npos);
  EXPECT_TRUE(warning(run, "q_divergence")) << run.warnings.dump(2);
}

TEST(Diagnostics_App, SettingsThatUndoReplayAreNamed) {
  const TrainedRun run =
      train("dqn_settings", kCartPoleDqn +
                                " --set buffer_size=200 --set target_update_interval=1"
                                " --set total_steps=2000 --set learning_starts=500"
                                " --set eval_episodes=2");
  EXPECT_NE(message_of(warning(run, "replay_too_small")).find("buffer_size"), std::string::npos)
      << run.warnings.dump(2);
  EXPECT_TRUE(warning(run, "target_every_update")) << run.warnings.dump(2);
}

TEST(Diagnostics_App, ANaNStopsTrainingAtOnceAndTheLastFinitePolicyIsShipped) {
  const TrainedRun run = train("dqn_nan", kCartPoleDqn +
                                              " --set learning_rate=1e12 --set max_grad_norm=0"
                                              " --set total_steps=10000 --set eval_episodes=3");
  const auto nan = warning(run, "non_finite");
  ASSERT_TRUE(nan) << run.warnings.dump(2);
  const int step = (*nan)["step"].get<int>();
  EXPECT_EQ(run.summary["env_steps"].get<int>(), step) << "stopped at the step it was seen";
  EXPECT_LT(step, 10000);
  EXPECT_NE(message_of(nan).find("learning_rate"), std::string::npos) << message_of(nan);
  EXPECT_NE(message_of(nan).find("the last whose numbers were finite"), std::string::npos)
      << message_of(nan);
  EXPECT_TRUE(std::isfinite(run.summary["eval_mean_return"].get<double>()));
}

TEST(Diagnostics_App, SacBeforeItsFirstUpdateIsNotToldItsTemperatureCollapsed) {
  // Logs every 500 steps; nothing is learned before step 1,600, so alpha is
  // still its starting 1 at the first logs.
  const TrainedRun run =
      train("sac_late_start", kContinuousControl +
                                  " --set learning_starts=1600"
                                  " --set total_steps=2000 --set eval_episodes=2");
  EXPECT_FALSE(warning(run, "temperature_collapsed")) << run.warnings.dump(2);
  // The first log row (step 500) reports the temperature as it stands.
  std::istringstream progress(rl::read_text_file(run.dir / "progress.csv"));
  std::string header, first_row;
  std::getline(progress, header);
  std::getline(progress, first_row);
  std::istringstream names(header), values(first_row);
  std::string name, value;
  while (std::getline(names, name, ',') && std::getline(values, value, ',') && name != "ent_coef") {
  }
  ASSERT_EQ(name, "ent_coef") << header;
  EXPECT_DOUBLE_EQ(std::stod(value), 1.0) << first_row;
}

TEST(Diagnostics_App, TheShippedTunedConfigsRaiseNone) {
  for (const std::string& command : {kCartPoleDqn, kLunarLander + " --config ppo_cartpole",
                                     kLunarLander + " --config a2c_cartpole"}) {
    const TrainedRun run = train("tuned", command + " --seed 1 --set eval_episodes=10");
    EXPECT_TRUE(run.summary.contains("warnings")) << command;
    EXPECT_EQ(run.warnings, json::array()) << command;
  }
}

}  // namespace
