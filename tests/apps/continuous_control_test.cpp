// continuous_control as a user runs it: SAC on Pendulum-v1 writes the run
// folder's files and a policy that plays in the env's units, every shipped
// config runs, a stopped run resumes to the same numbers, and an env without
// Box actions is refused.
#include <gtest/gtest.h>
#include <torch/script.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "rl/files.hpp"
#include "tests/support/app_process.hpp"
#include "tests/support/scratch.hpp"

namespace {
namespace fs = std::filesystem;
using rl::testing::read_json;
using rl::testing::run_command;

const std::string kContinuousControl = CONTINUOUS_CONTROL_BIN;

fs::path fresh(const std::string& name) {
  const auto dir = rl::testing::scratch_path("continuous_control_test", name);
  fs::remove_all(dir);
  return dir;
}

const std::string kShort =
    " --set total_steps=1200 --set learning_starts=200 --set eval_episodes=3"
    " --set check.episodes=0 --set log_every=200 --set checkpoint_every=600";

TEST(ContinuousControl_App, SacOnPendulumWritesTheRunFolder) {
  const auto dir = fresh("pendulum");
  const auto result = run_command(kContinuousControl + kShort + " --seed 2 --out " + dir.string());
  ASSERT_EQ(result.status, 0) << result.output;
  for (const char* file :
       {"config.yaml", "progress.csv", "returns.png", "losses.png", "policy.pt", "summary.json"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["env"], "Pendulum-v1");
  EXPECT_EQ(summary["algo"], "sac");
  EXPECT_EQ(summary["env_steps"], 1200);
  EXPECT_EQ(summary["eval_episodes"], 3);
  EXPECT_LE(summary["eval_mean_return"].get<double>(), 0.0);  // Pendulum's rewards are <= 0
  // The policy's actions are torques in Pendulum's Box [-2, 2].
  auto policy = torch::jit::load((dir / "policy.pt").string());
  const auto actions = policy.forward({torch::randn({64, 3}) * 3}).toTensor();
  ASSERT_EQ(actions.sizes(), (std::vector<std::int64_t>{64, 1}));
  EXPECT_LE(actions.abs().max().item<float>(), 2.0f);
}

TEST(ContinuousControl_App, Td3AndDdpgRunFromTheirShippedConfigs) {
  for (const std::string algo : {"td3", "ddpg"}) {
    const auto dir = fresh(algo);
    const auto result =
        run_command(kContinuousControl + " --algo " + algo + kShort + " --out " + dir.string());
    ASSERT_EQ(result.status, 0) << result.output;
    const auto summary = read_json(dir / "summary.json");
    EXPECT_EQ(summary["algo"], algo);
    EXPECT_EQ(summary["env_steps"], 1200);
    EXPECT_TRUE(fs::exists(dir / "losses.png")) << algo;
    const auto config = rl::read_text_file(dir / "config.yaml");
    EXPECT_NE(config.find(algo == "td3" ? "twin_critics: true" : "twin_critics: false"),
              std::string::npos)
        << config;
  }
  // A SAC key in a TD3 run is an unknown key, named as such.
  const auto wrong = run_command(kContinuousControl + " --algo td3 --set ent_coef=0.1 --out " +
                                 fresh("wrong_key").string());
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.output.find("ent_coef"), std::string::npos) << wrong.output;
}

TEST(ContinuousControl_App, MountainCarRunsWithParameterNoiseAndNamesABadNoiseKind) {
  const auto dir = fresh("mountain_car");
  const auto result = run_command(kContinuousControl + " --config td3_mountain_car" + kShort +
                                  " --out " + dir.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(read_json(dir / "summary.json")["env"], "MountainCarContinuous-v0");
  const auto config = rl::read_text_file(dir / "config.yaml");
  EXPECT_NE(config.find("action_noise_type: parameter"), std::string::npos) << config;
  const auto wrong = run_command(kContinuousControl + " --algo td3 --set action_noise_type=pink" +
                                 kShort + " --out " + fresh("bad_noise").string());
  EXPECT_NE(wrong.status, 0);
  EXPECT_NE(wrong.output.find("action_noise_type"), std::string::npos) << wrong.output;
}

TEST(ContinuousControl_App, SacAndTd3RunOnTheContinuousLunarLander) {
  for (const std::string config : {"sac_lunar_lander", "td3_lunar_lander"}) {
    const auto dir = fresh(config);
    const auto result =
        run_command(kContinuousControl + " --config " + config + kShort + " --out " + dir.string());
    ASSERT_EQ(result.status, 0) << result.output;
    const auto summary = read_json(dir / "summary.json");
    EXPECT_EQ(summary["env"], "LunarLander-v3");
    EXPECT_EQ(summary["env_kwargs"]["continuous"], "true");
    EXPECT_EQ(summary["env_steps"], 1200);
    // Two engines' throttles, each in [-1, 1].
    auto policy = torch::jit::load((dir / "policy.pt").string());
    const auto actions = policy.forward({torch::randn({64, 8})}).toTensor();
    ASSERT_EQ(actions.sizes(), (std::vector<std::int64_t>{64, 2})) << config;
    EXPECT_LE(actions.abs().max().item<float>(), 1.0f) << config;
  }
}

TEST(ContinuousControl_App, AStoppedRunResumesToTheSameNumbers) {
  const auto whole = fresh("whole"), stopped = fresh("stopped");
  ASSERT_EQ(run_command(kContinuousControl + kShort + " --out " + whole.string()).status, 0);
  const auto first =
      run_command(kContinuousControl + kShort + " --stop-after 700 --out " + stopped.string());
  ASSERT_EQ(first.status, 0) << first.output;
  const auto resumed = run_command(kContinuousControl + " --resume " + stopped.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  const auto a = read_json(whole / "summary.json"), b = read_json(stopped / "summary.json");
  EXPECT_EQ(a["eval_mean_return"], b["eval_mean_return"]);
  EXPECT_EQ(a["env_steps"], b["env_steps"]);
}

TEST(ContinuousControl_App, AnEnvWithoutBoxActionsIsRefused) {
  const auto dir = fresh("cartpole");
  const auto result = run_command(kContinuousControl + " --env CartPole-v1 --out " + dir.string());
  EXPECT_NE(result.status, 0);
  EXPECT_NE(result.output.find("actions Discrete(2), which this program cannot use"),
            std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(dir / "config.yaml"));
}

}  // namespace
