// The apps as a user runs them: exit status, files written, JSON printed, and
// one-line errors for bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "envs/registry.hpp"
#include "rl/files.hpp"
#include "rl/render/canvas.hpp"
#include "rl/run_lock.hpp"
#include "rl/tensorboard.hpp"
#include "tests/support/app_process.hpp"
#include "tests/support/interrupted_run.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/video_probe.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

using Run = rl::testing::CommandResult;
Run run(const std::string& command) { return rl::testing::run_command(command); }

// A fresh (removed) path per name: the apps create their run folders themselves.
fs::path scratch(const std::string& name) {
  const fs::path dir = rl::testing::scratch_path("apps_test", name);
  fs::remove_all(dir);
  return dir;
}

using rl::testing::read_json;

/// The frames of each evaluation episode a run filmed (--video): the summary
/// lists an MP4 and a GIF per episode, in order: the MP4 holds the frames
/// (the one after reset and one per step) at `size`, the GIF the same or,
/// for a long episode, at most 150 of them, shrunk to at most 300 pixels wide.
std::vector<int> filmed_frames(const fs::path& dir, int episodes, std::array<int, 2> size) {
  const auto videos = read_json(dir / "summary.json")["videos"];
  std::vector<int> frames;
  EXPECT_EQ(videos.size(), 2u * static_cast<std::size_t>(episodes)) << videos;
  for (int k = 0; k < episodes && 2u * k + 1 < videos.size(); ++k) {
    const std::string name = "videos/evaluation-episode-" + std::to_string(k);
    EXPECT_EQ(videos[2 * k], name + ".mp4");
    EXPECT_EQ(videos[2 * k + 1], name + ".gif");
    const auto mp4 = rl::testing::probe_video(dir / (name + ".mp4"));
    const auto gif = rl::testing::probe_video(dir / (name + ".gif"));
    EXPECT_EQ(mp4.width, size[0]);
    EXPECT_EQ(mp4.height, size[1]);
    EXPECT_LE(gif.width, 300);
    EXPECT_EQ(gif.width * size[1], gif.height * size[0]) << "the GIF keeps the frame's shape";
    EXPECT_EQ(rl::testing::gif_mismatch(mp4, gif), "");
    EXPECT_GE(mp4.frames, 2);
    frames.push_back(mp4.frames);
  }
  return frames;
}

const std::string kRlEnv = RL_ENV_BIN;
const std::string kFrozenLake = FROZEN_LAKE_BIN;
const std::string kCartPoleDqn = CARTPOLE_DQN_BIN;
const std::string kLunarLander = LUNAR_LANDER_BIN;
const std::string kWindyMountainCar = WINDY_MOUNTAIN_CAR_BIN;

TEST(RlEnv_App, ListInfoAndErrors) {
  const auto list = run(kRlEnv + " list");
  EXPECT_EQ(list.status, 0);
  EXPECT_NE(list.output.find("FrozenLake8x8-v1"), std::string::npos);
  const auto info = run(kRlEnv + " info FrozenLake8x8-v1");
  ASSERT_EQ(info.status, 0) << info.output;
  const auto parsed = json::parse(info.output);
  EXPECT_EQ(parsed["max_episode_steps"], 200);
  EXPECT_EQ(parsed["observation_space"]["n"], 64);
  const auto unknown = run(kRlEnv + " info FrozenLake-v9");
  EXPECT_NE(unknown.status, 0);
  EXPECT_NE(unknown.output.find("registered IDs"), std::string::npos) << unknown.output;
  const auto bad_kw = run(kRlEnv + " info FrozenLake-v1 --kw is_slippery");
  EXPECT_NE(bad_kw.status, 0);
  EXPECT_NE(bad_kw.output.find("key=value"), std::string::npos) << bad_kw.output;
}

TEST(RlEnv_App, ModelEqualsTheLibrarysTable) {
  const auto model = run(kRlEnv + " model FrozenLake-v1 --kw is_slippery=true");
  ASSERT_EQ(model.status, 0) << model.output;
  const auto table = json::parse(model.output);
  auto env = rl::make("FrozenLake-v1");
  ASSERT_EQ(table.size(), 16u);
  for (int s = 0; s < 16; ++s) {
    for (int a = 0; a < 4; ++a) {
      const auto& outcomes = table[std::to_string(s)][std::to_string(a)];
      const auto& expected = env->model()->outcomes(s, a);
      ASSERT_EQ(outcomes.size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(outcomes[i][0].get<double>(), expected[i].probability);
        EXPECT_EQ(outcomes[i][1].get<int>(), expected[i].next_state);
        EXPECT_EQ(outcomes[i][3].get<bool>(), expected[i].terminated);
      }
    }
  }
}

TEST(RlEnv_App, RenderWritesTheFrameAfterTheActionsOrTheirSheet) {
  const fs::path dir = scratch("render");
  fs::create_directories(dir);
  const auto frame = run(kRlEnv + " render CartPole-v1 --seed 3 --actions 1,1,1 --out " +
                         (dir / "cart_pole.png").string());
  ASSERT_EQ(frame.status, 0) << frame.output;
  const rl::RgbFrame picture = rl::read_png(dir / "cart_pole.png");
  EXPECT_EQ(picture.width, 600);
  EXPECT_EQ(picture.height, 400);
  // The same state through the library: the same pixels.
  auto env = rl::make("CartPole-v1");
  env->reset_flat(3);
  for (int k = 0; k < 3; ++k) env->step_flat(Eigen::VectorXf::Constant(1, 1));
  EXPECT_EQ(picture.pixels, env->render().pixels);

  // A sheet of every step, stopping where FrozenLake's episode ends (at G,
  // after six of the eight actions): seven frames, a row of at most eight.
  const auto sheet = run(kRlEnv +
                         " render FrozenLake-v1 --kw is_slippery=false --actions 2,2,1,1,1,2,0,0"
                         " --sheet --out " +
                         (dir / "lake.png").string());
  ASSERT_EQ(sheet.status, 0) << sheet.output;
  EXPECT_EQ(rl::read_png(dir / "lake.png").width, 8 + 7 * 256 + 6 * 6 + 8);
  const auto team = run(kRlEnv + " render Foraging-8x8-2p-2f-v3 --seed 1 --actions 1:2,5:5 --out " +
                        (dir / "foraging.png").string());
  ASSERT_EQ(team.status, 0) << team.output;
  EXPECT_EQ(rl::read_png(dir / "foraging.png").width, 1 + 8 * 51);

  // Every frame as a video, at the env's frames a second.
  for (const char* video : {"lander.mp4", "lander.gif"}) {
    const auto recorded =
        run(kRlEnv + " render LunarLander-v3 --seed 5 --actions 0,2,2,3,1 --out " +
            (dir / video).string());
    ASSERT_EQ(recorded.status, 0) << recorded.output;
    EXPECT_TRUE(recorded.output.empty()) << "FFmpeg's notes: " << recorded.output;
    EXPECT_GT(fs::file_size(dir / video), 100u) << video;
  }

  // The trading envs draw their chart.
  const auto chart = run(kRlEnv + " render WorkshopStockTrading-v0 --actions 1,0,0 --out " +
                         (dir / "trading.png").string());
  ASSERT_EQ(chart.status, 0) << chart.output;
  EXPECT_EQ(rl::read_png(dir / "trading.png").width, 600);

  for (const std::string& bad :
       {" render CartPole-v1 --out " + (dir / "cart_pole.avi").string(),
        " render CartPole-v1 --state 1,2 --out " + (dir / "bad_state.png").string(),
        " render CartPole-v1 --actions 7 --out " + (dir / "bad_action.png").string()}) {
    const auto refused = run(kRlEnv + bad);
    EXPECT_EQ(refused.status, 1) << bad;
    EXPECT_EQ(std::count(refused.output.begin(), refused.output.end(), '\n'), 1) << refused.output;
  }
  EXPECT_FALSE(fs::exists(dir / "bad_state.png"));
  EXPECT_FALSE(fs::exists(dir / "bad_action.png"));
}

TEST(RlEnv_App, ReplayStopsAtTermination) {
  const auto replay =
      run(kRlEnv + " replay FrozenLake-v1 --kw is_slippery=false --actions 2,2,1,1,1,2,0,0");
  ASSERT_EQ(replay.status, 0) << replay.output;
  std::istringstream lines(replay.output);
  std::vector<json> steps;
  for (std::string line; std::getline(lines, line);) steps.push_back(json::parse(line));
  ASSERT_EQ(steps.size(), 6u) << "the two actions after reaching G are not applied";
  EXPECT_EQ(steps.back()["obs"][0], 15);
  EXPECT_EQ(steps.back()["reward"], 1.0);
  EXPECT_TRUE(steps.back()["terminated"].get<bool>());
  const auto from_state =
      run(kRlEnv + " replay FrozenLake-v1 --kw is_slippery=false --state 14 --actions 2");
  EXPECT_EQ(json::parse(from_state.output)["obs"][0], 15);
  const auto truncated =
      run(kRlEnv +
          " replay FrozenLake-v1 --kw max_episode_steps=2 --kw is_slippery=false --actions 0,0,0");
  std::istringstream tl(truncated.output);
  std::string first, second, third;
  std::getline(tl, first), std::getline(tl, second);
  EXPECT_TRUE(json::parse(second)["truncated"].get<bool>());
  EXPECT_FALSE(json::parse(second)["terminated"].get<bool>());
  EXPECT_FALSE(std::getline(tl, third));
}

TEST(RlEnv_App, ResetPrintsGymnasiumsFirstObservationsAndTheStreamGoingOn) {
  // MountainCar-v0 draws its start from numpy's default_rng(0): -0.4726077 then -0.5460427.
  const auto reset = run(kRlEnv + " reset MountainCar-v0 --seed 0 --times 2");
  ASSERT_EQ(reset.status, 0) << reset.output;
  std::istringstream lines(reset.output);
  std::string first, second;
  std::getline(lines, first), std::getline(lines, second);
  // Floats are printed in their shortest exact form: they read back as the same float.
  EXPECT_EQ(json::parse(first)["obs"][0].get<float>(), static_cast<float>(-0.4726076625357092));
  EXPECT_EQ(json::parse(second)["obs"][0].get<float>(), static_cast<float>(-0.5460426572472259));
  EXPECT_NE(run(kRlEnv + " reset MountainCar-v0 --seed 0 --times 0").status, 0);
}

TEST(RlEnv_App, MultiAgentEnvsTakeJointActionsAndPrintAListPerAgent) {
  // lbforaging's own first observations for seed 0 (tests/envs/multi_agent).
  const auto reset = run(kRlEnv + " reset Foraging-8x8-2p-2f-coop-v3 --seed 0");
  ASSERT_EQ(reset.status, 0) << reset.output;
  EXPECT_EQ(json::parse(reset.output)["obs"],
            json::parse("[[2,5,2,4,6,2,5,4,1,2,0,1],[2,5,2,4,6,2,2,0,1,5,4,1]]"));
  const auto replay = run(kRlEnv + " replay CoopGoal-v0 --seed 7 --actions 3:2,1:1");
  ASSERT_EQ(replay.status, 0) << replay.output;
  std::istringstream lines(replay.output);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    const auto step = json::parse(line);
    EXPECT_EQ(step["obs"].size(), 2u);
    EXPECT_EQ(step["rewards"].size(), 2u);
    EXPECT_FALSE(step["terminated"].get<bool>());
    ++count;
  }
  EXPECT_EQ(count, 2);
  const auto info = run(kRlEnv + " info Foraging-2s-8x8-2p-2f-coop-v3");
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_EQ(json::parse(info.output)["agents"], 2);
  EXPECT_EQ(json::parse(info.output)["preset"]["sight"], "2");
  EXPECT_NE(run(kRlEnv + " list").output.find("CoopGoal-v0"), std::string::npos);
  const auto bad = run(kRlEnv + " replay CoopGoal-v0 --actions 3");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("1 actions for 2 agents"), std::string::npos) << bad.output;
  EXPECT_EQ(run(kRlEnv + " check Foraging-10x10-3p-3f-v3").status, 0);
}

TEST(RlEnv_App, CheckAndBench) {
  const auto check = run(kRlEnv + " check FrozenLake8x8-v1");
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_NE(check.output.find("all checks passed"), std::string::npos);
  const auto bench = run(kRlEnv + " bench FrozenLake-v1 --steps 100000");
  ASSERT_EQ(bench.status, 0) << bench.output;
  EXPECT_GT(json::parse(bench.output)["steps_per_s"].get<double>(), 0.0);
}

TEST(FrozenLake_App, WritesTheContractFilesAndEvaluatesItsSavedTable) {
  const auto dir = scratch("train");
  const auto train =
      run(kFrozenLake +
          " --kw is_slippery=false --set episodes=500 --set eval_episodes=200 --seed 4 --video 2"
          " --out " +
          dir.string());
  ASSERT_EQ(train.status, 0) << train.output;
  // The solved lake's shortest path takes six steps: seven frames of 256 x 256.
  EXPECT_EQ(filmed_frames(dir, 2, {256, 256}), std::vector<int>({7, 7}));
  for (const char* file : {"config.yaml", "progress.csv", "summary.json", "learning_curve.png",
                           "q_table.png", "policy.png", "q_table.csv"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  ASSERT_TRUE(fs::exists(dir / "tensorboard"));
  const auto event_file = fs::directory_iterator(dir / "tensorboard")->path();
  const auto events = rl::read_scalar_events(event_file);
  auto count = [&](const std::string& tag) {
    return std::count_if(events.begin(), events.end(),
                         [&](const auto& event) { return event.tag == tag; });
  };
  EXPECT_EQ(count("charts/episodic_return"), 500) << "one per training episode";
  EXPECT_EQ(count("losses/max_td_error"), 5) << "one at each of the five logging rows";
  EXPECT_EQ(events.size(), 500u + 5u * 6u) << "returns, and six scalars at each logging row";
  EXPECT_EQ(count("charts/success_rate"), 5);
  const auto summary = read_json(dir / "summary.json");
  for (const char* key : {"eval_mean_return", "eval_std_return", "eval_episodes", "env_steps",
                          "train_seconds", "seed", "success_rate", "optimal_success_rate"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["success_rate"], 1.0);
  EXPECT_EQ(summary["optimal_success_rate"], 1.0);
  EXPECT_EQ(summary["seed"], 4);

  const auto again = scratch("eval");
  const auto eval =
      run(kFrozenLake + " --kw is_slippery=false --set eval_episodes=200 --eval-only --qtable " +
          (dir / "q_table.csv").string() + " --out " + again.string());
  ASSERT_EQ(eval.status, 0) << eval.output;
  EXPECT_EQ(read_json(again / "summary.json")["success_rate"], 1.0);
}

TEST(FrozenLake_App, WorkshopConfigExplainsItsFailure) {
  const auto dir = scratch("workshop");
  const auto result =
      run(kFrozenLake + " --config workshop --set eval_episodes=100 --out " + dir.string());
  ASSERT_EQ(result.status, 0) << result.output;
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["success_rate"], 0.0);
  bool floor_warning = false;
  for (const auto& w : summary["warnings"])
    floor_warning |= w["code"] == "exploration_floor_before_reward";
  EXPECT_TRUE(floor_warning) << summary["warnings"].dump();
  EXPECT_NE(result.output.find("tie_break=random"), std::string::npos) << result.output;
}

TEST(FrozenLake_App, BadInputIsAOneLineError) {
  const auto dir = scratch("bad");
  auto result = run(kFrozenLake + " --set alpah=0.5 --out " + dir.string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("'alpha.' keys"), std::string::npos) << result.output;
  result = run(kFrozenLake + " --set gamma=2 --out " + dir.string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("gamma"), std::string::npos) << result.output;
  result = run(kFrozenLake + " --config no_such.yaml --out " + dir.string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("no_such.yaml"), std::string::npos) << result.output;
  std::ofstream(dir.string() + ".csv") << "state,q0,q1,q2,q3\n0,1,2,3\n";
  result =
      run(kFrozenLake + " --eval-only --qtable " + dir.string() + ".csv --out " + dir.string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find(":2:"), std::string::npos) << result.output;
  result = run(kFrozenLake + " --env CartPole-v1 --out " + dir.string());
  EXPECT_EQ(result.status, 1);
}

TEST(CartPoleDqn_App, TrainsExportsAndEvaluatesItsPolicyAgain) {
  const auto dir = scratch("dqn");
  const auto train =
      run(kCartPoleDqn +
          " --set total_steps=3000 --set learning_starts=500 --set eval_episodes=5 --seed 2"
          " --video 1 --out " +
          dir.string());
  ASSERT_EQ(train.status, 0) << train.output;
  EXPECT_EQ(filmed_frames(dir, 1, {600, 400}).size(), 1u);
  for (const char* file :
       {"config.yaml", "progress.csv", "summary.json", "returns.png", "loss.png", "policy.pt"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["env_steps"], 3000);
  EXPECT_EQ(summary["threads"], 1);
  const auto again = scratch("dqn_eval");
  const auto eval = run(kCartPoleDqn + " --eval-only --policy " + (dir / "policy.pt").string() +
                        " --set eval_episodes=5 --seed 2 --out " + again.string());
  ASSERT_EQ(eval.status, 0) << eval.output;
  EXPECT_EQ(read_json(again / "summary.json")["eval_mean_return"], summary["eval_mean_return"])
      << "the saved policy is the evaluated one";
}

using rl::testing::progress_without_times;

/// A summary without the timings that differ from run to run (the greedy
/// checks' seconds), to compare a resumed run with a whole one.
nlohmann::json without_timings(nlohmann::json summary) {
  if (summary.contains("checks")) {
    summary["checks"].erase("solved_seconds");
    summary["checks"].erase("seconds_to_solve");
  }
  return summary;
}

TEST(CartPoleDqn_App, ResumeAfterAKillEndsWithTheSameNumbers) {
  const std::string settings =
      " --seed 5 --set total_steps=10000 --set checkpoint_every=1000 --set eval_episodes=10"
      " --set check.episodes=4 --set check.solved_return=150 --set check.min_gap=500"
      " --set n_step=3";
  const auto whole = scratch("whole");
  ASSERT_EQ(run(kCartPoleDqn + settings + " --out " + whole.string()).status, 0);
  const auto a_timed = read_json(whole / "summary.json");
  // Killed 500 steps before the greedy checks stop the whole run, so that the
  // resumed run must carry the checks' state across to stop at the same step.
  ASSERT_TRUE(a_timed["checks"]["solved"]) << a_timed["checks"];
  const int solved_step = a_timed["checks"]["solved_step"].get<int>();
  ASSERT_GT(solved_step, 1500) << "a checkpoint before the kill point";
  EXPECT_EQ(a_timed["checks"]["steps_to_solve"], a_timed["checks"]["solved_step"]);
  EXPECT_GT(a_timed["checks"]["seconds_to_solve"].get<double>(), 0.0);
  const auto killed = scratch("killed");
  const auto first = run(kCartPoleDqn + settings + " --stop-after " +
                         std::to_string(solved_step - 500) + " --out " + killed.string());
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_FALSE(fs::exists(killed / "summary.json"));
  const auto resumed = run(kCartPoleDqn + " --resume " + killed.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  const auto a = without_timings(a_timed);
  const auto b = without_timings(read_json(killed / "summary.json"));
  for (const char* key : {"eval_mean_return", "eval_std_return", "env_steps", "updates", "episodes",
                          "train_mean_return_100", "checks"}) {
    EXPECT_EQ(a[key], b[key]) << key;
  }
  EXPECT_EQ(progress_without_times(whole / "progress.csv"),
            progress_without_times(killed / "progress.csv"));
  EXPECT_TRUE(b["resumed"].get<bool>());
  const auto nothing = run(kCartPoleDqn + " --resume " + scratch("empty").string());
  EXPECT_EQ(nothing.status, 1);
  EXPECT_NE(nothing.output.find("config.yaml"), std::string::npos) << nothing.output;
}

TEST(CartPoleDqn_App, ARunFolderInUseIsRefusedAndKeepsItsFiles) {
  const auto dir = scratch("in_use");
  fs::create_directories(dir);
  std::ofstream(dir / "config.yaml") << "env: CartPole-v1  # the running run's config\n";
  const rl::RunLock held(dir);  // this test process stands for a run in progress
  for (const std::string args : {" --set total_steps=500 --out ", " --resume "}) {
    const auto refused = run(kCartPoleDqn + args + dir.string());
    EXPECT_EQ(refused.status, 1) << refused.output;
    EXPECT_NE(refused.output.find("is in use"), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find("process " + std::to_string(getpid())), std::string::npos)
        << refused.output;
  }
  EXPECT_EQ(rl::read_text_file(dir / "config.yaml"),
            "env: CartPole-v1  # the running run's config\n");
  EXPECT_FALSE(fs::exists(dir / "progress.csv"));
}

/// Ctrl-C once `app` (run with `settings`) is a fifth of the way: it exits with
/// 130, keeps a checkpoint and its summary so far, and --resume ends with the
/// numbers of the same run never interrupted.
void expect_ctrl_c_resumes_to_the_whole_run(const std::string& app, const std::string& settings,
                                            const std::string& name) {
  const auto whole = scratch(name + "-uninterrupted");
  ASSERT_EQ(run(app + settings + " --out " + whole.string()).status, 0);
  const auto dir = scratch(name + "-interrupted");
  const auto interrupted = rl::testing::run_interrupted(app + settings + " --out " + dir.string(),
                                                        20, scratch(name + ".log"));
  ASSERT_EQ(interrupted.status, 130) << interrupted.output;
  const auto so_far = read_json(dir / "interrupted.json");
  EXPECT_TRUE(so_far["interrupted"].get<bool>());
  EXPECT_LT(so_far["env_steps"], read_json(whole / "summary.json")["env_steps"]);
  EXPECT_TRUE(fs::exists(dir / "checkpoint"));
  EXPECT_FALSE(fs::exists(dir / "summary.json")) << "summary.json is a finished run's";

  const auto resumed = run(app + " --resume " + dir.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  const auto a = without_timings(read_json(whole / "summary.json"));
  const auto b = without_timings(read_json(dir / "summary.json"));
  for (const char* key : {"eval_mean_return", "eval_std_return", "env_steps", "updates", "episodes",
                          "train_mean_return_100"}) {
    EXPECT_EQ(a[key], b[key]) << name << ": " << key;
  }
  EXPECT_FALSE(fs::exists(dir / "interrupted.json")) << "the resumed run is no longer interrupted";
  EXPECT_EQ(progress_without_times(whole / "progress.csv"),
            progress_without_times(dir / "progress.csv"))
      << name;
}

TEST(CartPoleDqn_App, CtrlCKeepsTheWorkAndResumesToTheUninterruptedNumbers) {
  expect_ctrl_c_resumes_to_the_whole_run(
      kCartPoleDqn,
      " --seed 3 --set total_steps=30000 --set check.episodes=0 --set eval_episodes=5", "dqn");
}

TEST(LunarLander_App, CtrlCDuringPpoOnLunarLanderResumesToTheUninterruptedNumbers) {
  expect_ctrl_c_resumes_to_the_whole_run(
      kLunarLander,
      " --config ppo --seed 2 --set total_steps=163840 --set n_steps=128"
      " --set log_every=4096 --set check.episodes=0"
      " --set eval_episodes=3",
      "ppo");
}

TEST(CartPoleDqn_App, SameSeedSameNumbersPinnedOrNot) {
  if (run("taskset -c 0 true").status != 0) GTEST_SKIP() << "taskset is not available";
  const std::string settings = " --seed 3 --set total_steps=4000 --set eval_episodes=5";
  const auto pinned = scratch("pinned");
  const auto free_running = scratch("free");
  ASSERT_EQ(run("taskset -c 0 " + kCartPoleDqn + settings + " --out " + pinned.string()).status, 0);
  ASSERT_EQ(run(kCartPoleDqn + settings + " --out " + free_running.string()).status, 0);
  EXPECT_EQ(progress_without_times(pinned / "progress.csv"),
            progress_without_times(free_running / "progress.csv"))
      << "one thread must mean one thread, BLAS included";
}

TEST(CartPoleDqn_App, BadPolicyFileIsAOneLineError) {
  const auto dir = scratch("dqn_bad");
  std::ofstream(dir.string() + ".pt") << "garbage";
  const auto result =
      run(kCartPoleDqn + " --eval-only --policy " + dir.string() + ".pt --out " + dir.string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("not a TorchScript file"), std::string::npos) << result.output;
  const auto bad_key = run(kCartPoleDqn + " --set n_steps=3 --out " + dir.string());
  EXPECT_EQ(bad_key.status, 1);
  EXPECT_NE(bad_key.output.find("did you mean 'n_step'"), std::string::npos) << bad_key.output;
}

}  // namespace

namespace {

TEST(LunarLander_App, PpoOnCartPoleWritesTheContractFiles) {
  const auto dir = scratch("ppo_cartpole");
  const auto train = run(kLunarLander +
                         " --config ppo_cartpole --set total_steps=2048 --set eval_episodes=3"
                         " --seed 4 --video 3 --out " +
                         dir.string());
  ASSERT_EQ(train.status, 0) << train.output;
  EXPECT_EQ(filmed_frames(dir, 3, {600, 400}).size(), 3u);
  for (const char* file :
       {"config.yaml", "progress.csv", "summary.json", "returns.png", "policy.pt"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["env"], "CartPole-v1");
  EXPECT_EQ(summary["env_steps"], 2048);
  EXPECT_EQ(summary["eval_episodes"], 3);
}

TEST(LunarLander_App, ContinuousActionsRunThroughTheSavedPolicy) {
  const auto dir = scratch("ppo_continuous");
  const auto train = run(kLunarLander +
                         " --kw continuous=true --set total_steps=1024 --set n_steps=64"
                         " --set num_envs=4 --set eval_episodes=2 --out " +
                         dir.string());
  ASSERT_EQ(train.status, 0) << train.output;
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["env_kwargs"]["continuous"], "true");
  EXPECT_TRUE(summary["eval_mean_return"].is_number());
}

TEST(LunarLander_App, AlgoChoosesReinforceOrA2c) {
  // REINFORCE's budget is episodes: 6 of them, 3 per update.
  const auto reinforce_dir = scratch("reinforce");
  const auto reinforce =
      run(kLunarLander + " --algo reinforce --set max_episodes=6 --set num_envs=3" +
          " --set eval_episodes=2 --out " + reinforce_dir.string());
  ASSERT_EQ(reinforce.status, 0) << reinforce.output;
  const auto summary = read_json(reinforce_dir / "summary.json");
  EXPECT_EQ(summary["algo"], "reinforce");
  EXPECT_EQ(summary["episodes"], 6);
  EXPECT_EQ(summary["updates"], 2);
  EXPECT_TRUE(fs::exists(reinforce_dir / "policy.pt"));

  const auto a2c_dir = scratch("a2c");
  const auto a2c = run(kLunarLander + " --config a2c_cartpole --set total_steps=400" +
                       " --set eval_episodes=2 --out " + a2c_dir.string());
  ASSERT_EQ(a2c.status, 0) << a2c.output;
  const auto a2c_summary = read_json(a2c_dir / "summary.json");
  EXPECT_EQ(a2c_summary["algo"], "a2c");
  EXPECT_EQ(a2c_summary["updates"], 10) << "one step per rollout of 8 envs x 5 steps";

  const auto ppo_setting = run(kLunarLander + " --config a2c_cartpole --set n_epochs=4 --out " +
                               scratch("a2c_bad").string());
  EXPECT_NE(ppo_setting.status, 0);
  EXPECT_NE(ppo_setting.output.find("n_epochs"), std::string::npos) << ppo_setting.output;
}

// A run stopped as if killed and resumed from its last checkpoint ends with
// the numbers of an uninterrupted one: PPO with greedy checks and normalised
// observations on CartPole, and REINFORCE on LunarLander (whose Box2D state
// is rebuilt by replaying the episode).
TEST(LunarLander_App, ResumeAfterAKillEndsWithTheSameNumbers) {
  const std::vector<std::pair<std::string, std::string>> runs{
      {"ppo",
       " --config ppo_cartpole --set total_steps=12288 --set checkpoint_every=2048"
       " --set normalize_observation=true --set check.min_gap=1000 --set eval_episodes=5"
       " --seed 2"},
      {"reinforce",
       " --algo reinforce --set max_episodes=16 --set num_envs=2"
       " --set checkpoint_every=400 --set eval_episodes=3 --seed 3"}};
  for (const auto& [name, settings] : runs) {
    const auto whole = scratch("resume_whole_" + name);
    ASSERT_EQ(run(kLunarLander + settings + " --out " + whole.string()).status, 0) << name;
    const auto killed = scratch("resume_killed_" + name);
    const auto first = run(kLunarLander + settings + " --stop-after " +
                           (name == "ppo" ? "5000" : "900") + " --out " + killed.string());
    ASSERT_EQ(first.status, 0) << first.output;
    EXPECT_FALSE(fs::exists(killed / "summary.json")) << name;
    ASSERT_TRUE(fs::exists(killed / "checkpoint" / "learner.pt")) << name;
    const auto resumed = run(kLunarLander + " --resume " + killed.string());
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    const auto a = without_timings(read_json(whole / "summary.json"));
    const auto b = without_timings(read_json(killed / "summary.json"));
    for (const char* key : {"eval_mean_return", "eval_std_return", "env_steps", "updates",
                            "episodes", "train_mean_return_100", "checks"}) {
      EXPECT_EQ(a[key], b[key]) << name << ": " << key;
    }
    EXPECT_EQ(progress_without_times(whole / "progress.csv"),
              progress_without_times(killed / "progress.csv"))
        << name;
    EXPECT_TRUE(b["resumed"].get<bool>());
  }
  const auto mixed = run(kLunarLander + " --resume " + scratch("resume_killed_ppo").string() +
                         " --set total_steps=5");
  EXPECT_EQ(mixed.status, 1);
  EXPECT_NE(mixed.output.find("--resume takes the run's own config"), std::string::npos)
      << mixed.output;
}

TEST(LunarLander_App, BadSettingsAreOneLineErrors) {
  const auto bad = run(kLunarLander + " --set algo=dqn --out " + scratch("bad").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("algo"), std::string::npos) << bad.output;
  const auto gravity = run(kLunarLander + " --kw gravity=-20 --out " + scratch("bad2").string());
  EXPECT_NE(gravity.status, 0);
  EXPECT_NE(gravity.output.find("gravity"), std::string::npos) << gravity.output;
}

TEST(WindyMountainCar_App, ScoresTheLearnedPolicyAgainstBothBaselines) {
  const auto dir = scratch("windy");
  const auto train = run(kWindyMountainCar +
                         " --set episodes=60 --set eval_episodes=50 --kw wind_strength=0.05"
                         " --video 1 --out " +
                         dir.string());
  ASSERT_EQ(train.status, 0) << train.output;
  EXPECT_EQ(filmed_frames(dir, 1, {600, 400}).size(), 1u);
  for (const char* file : {"config.yaml", "progress.csv", "summary.json", "returns.png",
                           "policy.png", "trajectory.png", "policy.txt", "tensorboard"}) {
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["env"], "WindyMountainCar-v0");
  EXPECT_EQ(summary["env_kwargs"]["wind_strength"], "0.05");
  for (const char* key : {"success_rate", "random_success_rate", "heuristic_success_rate"}) {
    ASSERT_TRUE(summary[key].is_number()) << key;
    EXPECT_GE(summary[key].get<double>(), 0.0);
    EXPECT_LE(summary[key].get<double>(), 1.0);
  }
  EXPECT_GT(summary["random_success_rate"].get<double>(), 0.5)
      << "the workshop's wind carries even a random driver to the goal";
  EXPECT_NE(summary["finding"].get<std::string>().find("the wind, not the driver"),
            std::string::npos)
      << summary["finding"];
  EXPECT_NE(train.output.find("random reaches the goal"), std::string::npos) << train.output;
}

TEST(WindyMountainCar_App, SweepPlotsSuccessAgainstWindStrength) {
  const auto dir = scratch("windy_sweep");
  const auto sweep = run(kWindyMountainCar +
                         " --sweep --set ppo.total_steps=2048 --set eval_episodes=20"
                         " --set sweep_strengths=0,1 --out " +
                         dir.string());
  ASSERT_EQ(sweep.status, 0) << sweep.output;
  EXPECT_TRUE(fs::exists(dir / "sweep.png"));
  EXPECT_TRUE(fs::exists(dir / "sweep_steps.png"));
  const auto summary = read_json(dir / "summary.json");
  ASSERT_EQ(summary["sweep"].size(), 2u);
  EXPECT_EQ(summary["sweep"][1]["wind_strength"], 1.0);
  EXPECT_EQ(summary["env_kwargs"]["wind"], "force") << "the sweep's default config";
  EXPECT_EQ(summary["algo"], "ppo") << "the sweep's default learner";
  EXPECT_TRUE(summary["sweep"][0]["heuristic_success_rate"].is_number());
}

TEST(WindyMountainCar_App, PpoDrivesThroughStrongGusts) {
  // Gusts of 1.5 engine pushes: a random driver reaches the goal about half the
  // time, the heuristic 94-96 %; PPO matches it after 100k steps (94.5-96 % on
  // seeds 0-2 over 200 episodes; 1.3 s).
  const auto dir = scratch("windy_ppo");
  const auto train = run(kWindyMountainCar +
                         " --config force_wind --kw wind_strength=1.5"
                         " --set ppo.total_steps=100000 --set eval_episodes=200 --seed 4 --out " +
                         dir.string());
  ASSERT_EQ(train.status, 0) << train.output;
  EXPECT_TRUE(fs::exists(dir / "policy.pt"));
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["algo"], "ppo");
  EXPECT_GE(summary["success_rate"].get<double>(), 0.9) << summary["finding"];
  EXPECT_GT(summary["success_rate"].get<double>(),
            summary["random_success_rate"].get<double>() + 0.3);
}

TEST(WindyMountainCar_App, BadSettingsAreOneLineErrors) {
  const auto wind = run(kWindyMountainCar + " --kw wind=breeze --out " + scratch("wbad").string());
  EXPECT_NE(wind.status, 0);
  EXPECT_NE(wind.output.find("wind"), std::string::npos) << wind.output;
  const auto continuous =
      run(kWindyMountainCar + " --env MountainCarContinuous-v0 --out " + scratch("wbad2").string());
  EXPECT_NE(continuous.status, 0);
  EXPECT_NE(continuous.output.find("discrete"), std::string::npos) << continuous.output;
  const auto no_wind =
      run(kWindyMountainCar + " --sweep --env MountainCar-v0 --out " + scratch("wbad3").string());
  EXPECT_NE(no_wind.status, 0);
  EXPECT_NE(no_wind.output.find("wind_strength"), std::string::npos) << no_wind.output;
}

}  // namespace
