// The workshop app as a user runs it: Ctrl-C, and the same command again.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/files.hpp"
#include "rl/run_lock.hpp"
#include "tests/support/app_process.hpp"
#include "tests/support/interrupted_run.hpp"
#include "tests/support/scratch.hpp"

namespace {

namespace fs = std::filesystem;
using rl::testing::progress_without_times;
using rl::testing::read_json;
using rl::testing::run_command;

const std::string kWorkshop = WORKSHOP_BIN;

fs::path scratch(const std::string& name) {
  const fs::path dir = rl::testing::scratch_path("workshop_test", name);
  fs::remove_all(dir);
  return dir;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Workshop_App, CtrlCStopsTheRunInProgressAndTheSameCommandGoesOnToTheUninterruptedNumbers) {
  const std::string runs = " --seed 0 --only frozen_lake_deterministic,cartpole_dqn_tuned";
  const auto dir = scratch("interrupted");
  const std::string command = kWorkshop + runs + " --out " + dir.string();
  // Once the DQN is a tenth of its budget in (it solves CartPole later).
  const auto interrupted = rl::testing::run_interrupted(
      command, [&] { return rl::testing::percent_done(dir / "cartpole_dqn_tuned.log") >= 10; },
      scratch("interrupted.log"));
  ASSERT_EQ(interrupted.status, 130) << interrupted.output;
  EXPECT_TRUE(contains(interrupted.output, "go on with workshop --seed 0 --out"))
      << interrupted.output;
  EXPECT_TRUE(fs::exists(dir / "frozen_lake_deterministic" / "summary.json"));
  const auto so_far = read_json(dir / "cartpole_dqn_tuned" / "interrupted.json");
  EXPECT_TRUE(so_far.value("resumable", false)) << so_far.dump();
  EXPECT_FALSE(fs::exists(dir / "cartpole_dqn_tuned" / "summary.json"));
  const std::string report = rl::read_text_file(dir / "REPORT.md");
  EXPECT_TRUE(contains(report, "interrupted (see cartpole_dqn_tuned.log)")) << report;

  // A second workshop of another seed in the folder is refused, its runs kept.
  const auto other_seed =
      run_command(kWorkshop + " --seed 1 --only cartpole_dqn_tuned --out " + dir.string());
  EXPECT_EQ(other_seed.status, 1) << other_seed.output;
  EXPECT_TRUE(contains(other_seed.output, "holds the workshop of seed 0")) << other_seed.output;

  const auto again = run_command(command);
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_TRUE(contains(again.output, "frozen_lake_deterministic: finished before, read back"))
      << again.output;
  EXPECT_TRUE(contains(again.output, "--resume")) << again.output;
  EXPECT_FALSE(fs::exists(dir / "cartpole_dqn_tuned" / "interrupted.json"));
  const std::string log = rl::read_text_file(dir / "cartpole_dqn_tuned.log");
  EXPECT_TRUE(contains(log, "interrupted")) << "the log keeps the run's first part:\n" << log;

  const auto whole = scratch("uninterrupted");
  const auto uninterrupted =
      run_command(kWorkshop + " --seed 0 --only cartpole_dqn_tuned --out " + whole.string());
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.output;
  const auto a = read_json(whole / "cartpole_dqn_tuned" / "summary.json");
  const auto b = read_json(dir / "cartpole_dqn_tuned" / "summary.json");
  for (const char* key : {"eval_mean_return", "eval_std_return", "env_steps", "updates", "episodes",
                          "train_mean_return_100"}) {
    EXPECT_EQ(a[key], b[key]) << key;
  }
  EXPECT_EQ(progress_without_times(whole / "cartpole_dqn_tuned" / "progress.csv"),
            progress_without_times(dir / "cartpole_dqn_tuned" / "progress.csv"));
  const std::string finished = rl::read_text_file(dir / "REPORT.md");
  EXPECT_FALSE(contains(finished, "interrupted (see")) << finished;
  EXPECT_FALSE(contains(finished, "not run yet")) << finished;
}

TEST(Workshop_App, AnUnknownRunNameIsRefusedNamingTheKnownOnes) {
  const auto dir = scratch("unknown");
  const auto result = run_command(kWorkshop + " --only cartpole --out " + dir.string());
  EXPECT_NE(result.status, 0);
  EXPECT_TRUE(contains(result.output, "cartpole_dqn_tuned")) << result.output;
  EXPECT_FALSE(fs::exists(dir / "REPORT.md"));
}

TEST(Workshop_App, AFolderInUseIsRefusedNamingTheProcessThatHoldsIt) {
  const auto dir = scratch("in_use");
  fs::create_directories(dir);
  const rl::RunLock held(dir);  // this test process stands for a workshop in progress
  const auto refused =
      run_command(kWorkshop + " --only frozen_lake_deterministic --out " + dir.string());
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_TRUE(contains(refused.output, "is in use")) << refused.output;
  EXPECT_TRUE(contains(refused.output, "process " + std::to_string(getpid()))) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "frozen_lake_deterministic")) << "no run was started";
  EXPECT_FALSE(fs::exists(dir / "REPORT.md"));
}

TEST(Workshop_App, ASeedRecordThatIsNoWholeNumberIsRefusedNamingTheFile) {
  const auto dir = scratch("bad_seed");
  fs::create_directories(dir);
  std::ofstream(dir / "workshop.json") << R"({"seed": 1e300})";
  const auto refused =
      run_command(kWorkshop + " --only frozen_lake_deterministic --out " + dir.string());
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_TRUE(contains(refused.output, "workshop.json is malformed")) << refused.output;
  EXPECT_TRUE(contains(refused.output, "not a whole number")) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "frozen_lake_deterministic")) << "no run was started";
}

}  // namespace
