// Checkpoints that detect their own damage, as a user meets them: every file
// of a real checkpoint (DQN's, PPO's, SAC's, a QMIX team's), damaged in turn by
// a flipped byte and by truncation, is refused by --resume with the file's
// name, and left as it was. And a disk that fills while a run checkpoints: the
// run stops saying so, and its last whole checkpoint resumes to the numbers of
// a run that never met a full disk.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/checkpoint_folder.hpp"
#include "rl/files.hpp"
#include "tests/support/app_process.hpp"
#include "tests/support/scratch.hpp"

namespace {
namespace fs = std::filesystem;
using rl::testing::read_json;
using rl::testing::run_command;

const std::string kCartPoleDqn = CARTPOLE_DQN_BIN;
const std::string kLunarLander = LUNAR_LANDER_BIN;
const std::string kContinuousControl = CONTINUOUS_CONTROL_BIN;
const std::string kMultiAgent = MULTI_AGENT_BIN;

fs::path fresh(const std::string& name) {
  const auto dir = rl::testing::scratch_path("checkpoint_damage_test", name);
  fs::remove_all(dir);
  return dir;
}

enum class Damage { kFlippedByte, kTruncated };

void damage(const fs::path& file, Damage how) {
  std::string bytes = rl::read_text_file(file);
  if (how == Damage::kTruncated) {
    bytes.resize(bytes.size() / 2);
  } else {
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x01);
  }
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// `app` with `settings` (which stop it after a checkpoint) runs into a fresh
// folder `folder`, whose checkpoint is at `checkpoint`. Each file of that
// checkpoint is damaged, in a copy of the run, both ways; --resume must refuse
// it by the file's name and keep it as it was. The undamaged run then resumes.
void expect_every_damaged_file_refused(const std::string& app, const std::string& settings,
                                       const std::string& folder, const fs::path& checkpoint) {
  const auto run = fresh(folder);
  const auto stopped = run_command(app + settings + " --out " + run.string());
  ASSERT_EQ(stopped.status, 0) << stopped.output;
  const auto manifest = read_json(run / checkpoint / rl::kCheckpointManifest);
  ASSERT_GE(manifest["files"].size(), 4u) << manifest;
  for (const auto& entry : manifest["files"]) {
    if (entry["bytes"] == 0) continue;
    const std::string name = entry["file"];
    for (const auto how : {Damage::kFlippedByte, Damage::kTruncated}) {
      const auto copy = fresh(run.filename().string() + "-damaged");
      fs::copy(run, copy, fs::copy_options::recursive);
      const auto file = copy / checkpoint / name;
      damage(file, how);
      const std::string damaged = rl::read_text_file(file);
      const auto resumed = run_command(app + " --resume " + copy.string());
      EXPECT_EQ(resumed.status, 1) << name << ": " << resumed.output;
      EXPECT_NE(resumed.output.find(file.string() +
                                    (how == Damage::kTruncated ? " has " : " has checksum")),
                std::string::npos)
          << name << ": " << resumed.output;
      EXPECT_EQ(rl::read_text_file(file), damaged) << name << " is kept as it was";
      EXPECT_FALSE(fs::exists(copy / "summary.json")) << name;
    }
  }
  const auto copy = fresh(run.filename().string() + "-without-manifest");
  fs::copy(run, copy, fs::copy_options::recursive);
  fs::remove(copy / checkpoint / rl::kCheckpointManifest);
  const auto incomplete = run_command(app + " --resume " + copy.string());
  EXPECT_EQ(incomplete.status, 1) << incomplete.output;
  EXPECT_NE(incomplete.output.find("manifest.json is missing"), std::string::npos)
      << incomplete.output;

  const auto resumed = run_command(app + " --resume " + run.string());
  EXPECT_EQ(resumed.status, 0) << resumed.output;
}

TEST(CheckpointDamage_App, DqnRefusesEachDamagedFileByName) {
  expect_every_damaged_file_refused(
      kCartPoleDqn,
      " --set total_steps=3000 --set checkpoint_every=1000 --set eval_episodes=2"
      " --set check.episodes=2 --set check.min_gap=500 --set n_step=3 --stop-after 1500",
      "dqn", "checkpoint");
}

TEST(CheckpointDamage_App, PpoRefusesEachDamagedFileByName) {
  expect_every_damaged_file_refused(
      kLunarLander,
      " --config ppo_cartpole --set total_steps=6144 --set checkpoint_every=2048"
      " --set normalize_observation=true --set eval_episodes=2 --stop-after 3000",
      "ppo", "checkpoint");
}

TEST(CheckpointDamage_App, SacRefusesEachDamagedFileByName) {
  expect_every_damaged_file_refused(
      kContinuousControl,
      " --set total_steps=1200 --set learning_starts=200 --set eval_episodes=2"
      " --set check.episodes=0 --set checkpoint_every=600 --stop-after 700",
      "sac", "checkpoint");
}

TEST(CheckpointDamage_App, ATeamRefusesEachDamagedFileByName) {
  expect_every_damaged_file_refused(
      kMultiAgent,
      " --config foraging --env Foraging-5x5-2p-1f-coop-v3 --set algos=qmix --set seeds=1"
      " --set team_q.total_steps=2000 --set team_q.learning_starts=500 --set check.episodes=0"
      " --set eval_episodes=2 --set checkpoint_every=1000 --seed 3 --stop-after 1500",
      "qmix", fs::path("qmix") / "seed-3" / "checkpoint");
}

// Runs `command` in a shell whose files may not grow past `max_file_bytes`
// (RLIMIT_FSIZE, with SIGXFSZ ignored so that a write past it fails with EFBIG
// as a write to a full disk fails with ENOSPC); its status and output.
rl::testing::CommandResult run_with_file_size_limit(const std::string& command,
                                                    rlim_t max_file_bytes, const fs::path& log) {
  const pid_t child = fork();
  if (child == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{max_file_bytes, max_file_bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    const std::string shell = "exec " + command + " > " + log.string() + " 2>&1";
    execl("/bin/sh", "sh", "-c", shell.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, rl::read_text_file(log)};
}

TEST(CheckpointDamage_App, AFullDiskStopsTheRunAndKeepsTheLastWholeCheckpoint) {
  const std::string settings =
      " --seed 4 --set total_steps=6000 --set checkpoint_every=2000 --set eval_episodes=3"
      " --set check.episodes=0";
  const auto whole = fresh("never-full");
  ASSERT_EQ(run_command(kCartPoleDqn + settings + " --out " + whole.string()).status, 0);

  const auto run = fresh("disk-fills");
  ASSERT_EQ(
      run_command(kCartPoleDqn + settings + " --stop-after 2500 --out " + run.string()).status, 0);
  const auto checkpoint = run / "checkpoint";
  const std::string manifest = rl::read_text_file(checkpoint / rl::kCheckpointManifest);
  // The replay buffer, the largest file, never shrinks: at the next checkpoint
  // (step 4000) it can no longer be written, while the logs, far smaller, can.
  const auto replay_bytes = fs::file_size(checkpoint / "replay.pt");
  const auto full = run_with_file_size_limit(kCartPoleDqn + " --resume " + run.string(),
                                             replay_bytes - 1, fresh("disk-fills.log"));
  EXPECT_EQ(full.status, 1) << full.output;
  EXPECT_NE(full.output.find("replay.pt"), std::string::npos) << full.output;
  EXPECT_NE(full.output.find("the last whole checkpoint, " + checkpoint.string() + ", is kept"),
            std::string::npos)
      << full.output;
  EXPECT_EQ(rl::read_text_file(checkpoint / rl::kCheckpointManifest), manifest)
      << "the checkpoint at step 2000 is the one kept";
  EXPECT_FALSE(fs::exists(run.string() + "/checkpoint.tmp")) << "the half-written one is removed";
  EXPECT_FALSE(fs::exists(run / "summary.json"));

  // Space again: the kept checkpoint resumes to the never-full run's numbers.
  const auto resumed = run_command(kCartPoleDqn + " --resume " + run.string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  const auto a = read_json(whole / "summary.json"), b = read_json(run / "summary.json");
  for (const char* key :
       {"eval_mean_return", "env_steps", "updates", "episodes", "train_mean_return_100"}) {
    EXPECT_EQ(a[key], b[key]) << key;
  }
  EXPECT_EQ(rl::testing::progress_without_times(whole / "progress.csv"),
            rl::testing::progress_without_times(run / "progress.csv"));
}

}  // namespace
