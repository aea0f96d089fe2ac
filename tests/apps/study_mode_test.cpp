// Study mode end to end on frozen_lake (trials of well under a second): a
// study run to its budget by two workers whose best config reproduces its
// value, bad study files refused before any trial, and a study that survives a
// worker killed mid-trial and the whole command killed mid-study (with SQLite
// and with PostgreSQL storage), and two commands joining one study.
#include "apps/hyperparameter_study/study_mode.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "apps/common/app_runs.hpp"
#include "rl/files.hpp"
#include "rl/study/storage.hpp"
#include "tests/support/postgres.hpp"
#include "tests/support/scratch.hpp"

namespace rl::app::study {
namespace {
namespace fs = std::filesystem;
using rl::study::StoredTrial;
using rl::study::TrialState;

std::string lake_study(const std::string& name, const std::string& config, int trials) {
  return "name: " + name + "\napp: frozen_lake\nconfig: " + config +
         "\n"
         "sets: [eval_episodes=200, check.episodes=5, check.every=200, check.solved_return=1,\n"
         "       check.stop_when_solved=false]\n"
         "objective: success_rate\n"
         "direction: maximize\n"
         "trials: " +
         std::to_string(trials) +
         "\n"
         "sampler: tpe\n"
         "pruner: median\n"
         "fresh_seeds: 4\n"
         "params:\n"
         "  alpha.start: {type: float, low: 0.01, high: 0.5, log: true}\n"
         "  tie_break: {type: categorical, choices: [first, random]}\n";
}

fs::path fresh_dir(const std::string& name) {
  const auto dir = testing::scratch_path("study_mode_test", name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

StudyOptions options_for(const fs::path& dir, const std::string& study_text) {
  write_file_atomically(dir / "study.yaml", study_text);
  StudyOptions options;
  options.study_file = dir / "study.yaml";
  options.out = dir / "out";
  options.quiet = true;
  options.stale_after_seconds = 2;
  return options;
}

/// The trials of study `name` in the storage `options` name (its own study.db
/// unless --storage says otherwise).
std::vector<StoredTrial> stored_trials(const StudyOptions& options, const std::string& name) {
  auto storage = rl::study::open_storage(
      options.storage.empty() ? (options.out / "study.db").string() : options.storage);
  const auto file = rl::study::load_study_file(options.study_file);
  return storage->trials(storage->open_study(name, file.direction, file.spec()));
}

/// Every number 0..n-1 once; COMPLETE and PRUNED make the budget; every FAIL
/// was retried exactly once by a later trial.
void expect_whole_study(const std::vector<StoredTrial>& trials, int budget) {
  int counted = 0;
  std::map<int, int> retries;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(trials[i].trial.number, static_cast<int>(i)) << "a number lost or repeated";
    const auto state = trials[i].trial.state;
    EXPECT_NE(state, TrialState::kRunning) << "trial " << i << " left running";
    counted += state == TrialState::kComplete || state == TrialState::kPruned;
    if (trials[i].retry_of) ++retries[*trials[i].retry_of];
  }
  EXPECT_EQ(counted, budget);
  for (const auto& t : trials) {
    if (t.trial.state == TrialState::kFail) {
      EXPECT_EQ(retries[t.trial.number], 1)
          << "failed trial " << t.trial.number << " not retried once";
    }
  }
}

TEST(StudyMode_App, TwoWorkersRunAStudyToItsBudgetAndItsBestConfigReproducesIt) {
  const auto dir = fresh_dir("budget");
  auto options = options_for(
      dir, lake_study("budget", "deterministic", 10) + "report: [eval_mean_return, episodes]\n");
  options.workers = 2;
  const auto summary = run_study_mode(options);
  EXPECT_EQ(summary["n_trials"], 10);
  EXPECT_EQ(summary["n_failed"], 0);
  EXPECT_EQ(summary["n_complete"].get<int>() + summary["n_pruned"].get<int>(), 10);
  expect_whole_study(stored_trials(options, "budget"), 10);
  const auto csv = read_text_file(options.out / "trials.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 11) << csv;
  for (const char* plot : {"history.png", "importances.png", "best_curves.png",
                           "slice_alpha_start.png", "slice_tie_break.png"}) {
    EXPECT_TRUE(fs::exists(options.out / plot)) << plot;
  }
  const auto report = read_text_file(options.out / "REPORT.md");
  EXPECT_NE(report.find(fmt::format("Trial {}: success_rate = ", summary["best_trial"].get<int>())),
            std::string::npos)
      << report;
  EXPECT_NE(report.find(summary["fresh_seeds"]["finding"].get<std::string>()), std::string::npos)
      << "the final word is in the report";

  // best_config.yaml is the app's whole config: it runs as it is, with the
  // best trial's seed, to the same value.
  ASSERT_TRUE(fs::exists(options.out / "best_config.yaml"));
  RunRequest again;
  again.options.config = (options.out / "best_config.yaml").string();
  again.options.seed = summary["best_trial"].get<std::uint64_t>();  // one seed per trial
  again.options.out = (dir / "again").string();
  again.quiet = true;
  EXPECT_EQ(find_app_run("frozen_lake")(again)["success_rate"], summary["best_value"]);

  // The final word: best and starting config on seeds no trial used.
  const auto& fresh = summary["fresh_seeds"];
  ASSERT_EQ(fresh["best_values"].size(), 4u);
  ASSERT_EQ(fresh["baseline_values"].size(), 4u);
  EXPECT_GE(fresh["first_seed"].get<std::uint64_t>(), 10u) << "a trial's seed reused";
  const double p = fresh["probability_best_is_better"].get<double>();
  EXPECT_LE(fresh["probability_best_is_better_ci"][0].get<double>(), p);
  EXPECT_GE(fresh["probability_best_is_better_ci"][1].get<double>(), p);
  EXPECT_EQ(fresh["holds"].get<bool>(),
            fresh["probability_best_is_better_ci"][0].get<double>() > 0.5);
  // The report keys, side by side for both configs on the same fresh seeds.
  for (const char* key : {"eval_mean_return", "episodes"}) {
    for (const char* side : {"best", "baseline"}) {
      const auto& reported = fresh["report"][key][side];
      ASSERT_EQ(reported["values"].size(), 4u) << key << " " << side;
      EXPECT_LE(reported["iqm_ci"][0].get<double>(), reported["iqm"].get<double>());
      EXPECT_GE(reported["iqm_ci"][1].get<double>(), reported["iqm"].get<double>());
    }
  }
  EXPECT_NE(report.find("| eval_mean_return IQM |"), std::string::npos) << report;

  // Run again: the budget is reached, nothing more runs.
  EXPECT_EQ(run_study_mode(options)["n_trials"], 10);
}

TEST(StudyMode_App, BadStudyFilesAreRefusedBeforeAnyTrial) {
  const auto dir = fresh_dir("bad");
  const std::string good = lake_study("bad", "deterministic", 3);
  auto refusal = [&](const std::string& text) {
    try {
      run_study_mode(options_for(dir, text));
    } catch (const std::exception& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_NE(refusal(replaced("tie_break:", "no_such_key:")).find("no_such_key"), std::string::npos);
  EXPECT_NE(refusal(replaced("objective: success_rate", "objective: happiness")).find("happiness"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("app: frozen_lake", "app: chess")).find("cartpole_dqn"),
            std::string::npos)
      << "names the apps there are";
  EXPECT_NE(refusal(good + "report: [happiness]\n").find("report: frozen_lake's summary has no"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("check.every=200", "check.every=0")).find("periodic greedy checks"),
            std::string::npos);
  EXPECT_NE(refusal(replaced("choices: [first, random]", "choices: [first, sideways]"))
                .find("frozen_lake refuses"),
            std::string::npos)
      << "the last choice is checked too";
  EXPECT_FALSE(fs::exists(dir / "out" / "study.db")) << "a refused study started";
}

#ifdef HYPERPARAMETER_STUDY_BIN
/// Starts the study command in a process group of its own.
pid_t start_command(const StudyOptions& options, int workers) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string study = options.study_file.string(), out = options.out.string(),
                      count = std::to_string(workers);
    std::vector<const char*> arguments{HYPERPARAMETER_STUDY_BIN,
                                       "--study",
                                       study.c_str(),
                                       "--out",
                                       out.c_str(),
                                       "--workers",
                                       count.c_str(),
                                       "--stale-after",
                                       "2"};
    if (!options.storage.empty()) {
      arguments.push_back("--storage");
      arguments.push_back(options.storage.c_str());
    }
    arguments.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    execv(HYPERPARAMETER_STUDY_BIN, const_cast<char* const*>(arguments.data()));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

/// Waits until a trial is running with at least `finished` trials done; the running one.
std::optional<StoredTrial> wait_for_running(const StudyOptions& options, const std::string& name,
                                            int finished) {
  for (int tries = 0; tries < 6000; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (options.storage.empty() && !fs::exists(options.out / "study.db")) continue;
    try {
      const auto trials = stored_trials(options, name);
      int done = 0;
      const StoredTrial* running = nullptr;
      for (const auto& t : trials) {
        done += t.trial.state != TrialState::kRunning;
        if (t.trial.state == TrialState::kRunning) running = &t;
      }
      if (running && done >= finished) return *running;
    } catch (const std::exception&) {  // the study not created yet
    }
  }
  return std::nullopt;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Kills a worker mid-trial, then the whole command mid-study, in the study
/// folder `dir` with the storage `storage` ("" for its own study.db).
void expect_to_survive_kills(const fs::path& dir, const std::string& storage) {
  // Slippery 8x8 trials take about half a second: long enough to be killed in.
  auto options = options_for(dir, lake_study("kill", "slippery_8x8", 8));
  options.storage = storage;

  // 1. A worker killed mid-trial: the other fails its trial as stale, retries
  //    it and reaches the budget; the command reports the lost worker.
  const pid_t command = start_command(options, 2);
  const auto victim = wait_for_running(options, "kill", 1);
  ASSERT_TRUE(victim) << "no trial started";
  const pid_t worker = std::stoi(victim->worker.substr(victim->worker.rfind(':') + 1));
  ASSERT_EQ(kill(worker, SIGKILL), 0);
  EXPECT_NE(wait_exit(command), 0) << "the lost worker is reported";
  expect_whole_study(stored_trials(options, "kill"), 8);

  // 2. The whole command killed mid-study, then run again to its budget.
  write_file_atomically(options.study_file, lake_study("kill2", "slippery_8x8", 8));
  const pid_t second = start_command(options, 2);
  ASSERT_TRUE(wait_for_running(options, "kill2", 2)) << "no trial started";
  kill(-second, SIGKILL);
  wait_exit(second);
  const pid_t resumed = start_command(options, 2);
  EXPECT_EQ(wait_exit(resumed), 0);
  expect_whole_study(stored_trials(options, "kill2"), 8);
  const auto summary = nlohmann::json::parse(read_text_file(options.out / "summary.json"));
  EXPECT_EQ(summary["study"], "kill2");
}

TEST(StudyMode_App, SurvivesAKilledWorkerAndAKilledCommand) {
  expect_to_survive_kills(fresh_dir("kill"), "");
}

TEST(StudyMode_App, SurvivesKillsWithPostgresStorage) {
  if (testing::postgres_server().empty()) {
    GTEST_SKIP() << "no PostgreSQL server: ctest starts one and sets RL_TEST_POSTGRES";
  }
  const auto dir = fresh_dir("kill_postgres");
  expect_to_survive_kills(dir, testing::fresh_postgres("study_kill"));
  EXPECT_FALSE(fs::exists(dir / "out" / "study.db")) << "--storage was not used";
}

TEST(StudyMode_App, TwoCommandsJoinOneStudyThroughTheirStorage) {
  // Two commands, each with its own folder and one worker, share the study
  // through one SQLite file given as --storage, as commands on one machine
  // would (several machines would name a PostgreSQL database).
  const auto dir = fresh_dir("join");
  const auto shared = (dir / "shared.db").string();
  std::vector<StudyOptions> commands;
  for (const char* name : {"first", "second"}) {
    fs::create_directories(dir / name);
    auto options = options_for(dir / name, lake_study("joined", "slippery_8x8", 10));
    options.storage = "sqlite:///" + shared;  // an absolute path: four slashes in all
    commands.push_back(options);
  }
  std::vector<pid_t> pids;
  for (const auto& options : commands) pids.push_back(start_command(options, 1));
  for (const pid_t pid : pids) EXPECT_EQ(wait_exit(pid), 0);

  const auto trials = stored_trials(commands[0], "joined");
  expect_whole_study(trials, 10);
  std::set<std::string> workers;
  for (const auto& t : trials) workers.insert(t.worker);
  EXPECT_EQ(workers.size(), 2u) << "both commands took trials";
  for (const auto& options : commands) {
    EXPECT_FALSE(fs::exists(options.out / "study.db")) << "a command used its own storage";
    const auto summary = nlohmann::json::parse(read_text_file(options.out / "summary.json"));
    EXPECT_EQ(summary["n_trials"], 10) << "each command reports the whole study";
  }
}

/// A short DQN study whose trials resume from a checkpoint: each of its runs
/// is a second or so, long enough to be interrupted in.
std::string dqn_study(const std::string& name) {
  return "name: " + name +
         "\n"
         "app: cartpole_dqn\n"
         "config: tuned\n"
         "sets: [total_steps=6000, check.every=1500, check.episodes=3, "
         "check.stop_when_solved=false,\n"
         "       eval_episodes=3, checkpoint_every=0, threads=1]\n"
         "objective: eval_mean_return\n"
         "direction: maximize\n"
         "trials: 4\n"
         "sampler: tpe\n"
         "pruner: median\n"
         "fresh_seeds: 0\n"
         "params:\n"
         "  learning_rate.start: {type: float, low: 0.0005, high: 0.005, log: true}\n"
         "  gamma: {type: float, low: 0.95, high: 0.999}\n";
}

/// Waits until trial `number`'s first run has started (its config.yaml is written).
bool wait_for_run(const StudyOptions& options, int number) {
  const auto config = options.out / "trials" / std::to_string(number) / "seed_0" / "config.yaml";
  for (int tries = 0; tries < 6000 && !fs::exists(config); ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return fs::exists(config);
}

/// What a study's trials came to, without times or workers.
std::vector<std::string> outcomes(const std::vector<StoredTrial>& trials) {
  std::vector<std::string> rows;
  for (const auto& t : trials) {
    rows.push_back(fmt::format("{} {} {} {} {}", t.trial.number,
                               rl::study::to_string(t.trial.state),
                               nlohmann::json(t.trial.params).dump(),
                               t.trial.value ? fmt::format("{}", *t.trial.value) : "none",
                               nlohmann::json(t.trial.intermediate_values).dump()));
  }
  return rows;
}

TEST(StudyMode_App, CtrlCPausesTheTrialAndTheSameCommandGoesOnToTheUninterruptedNumbers) {
  const auto dir = fresh_dir("ctrl_c");
  fs::create_directories(dir / "whole");
  fs::create_directories(dir / "interrupted");
  const auto whole = options_for(dir / "whole", dqn_study("ctrl-c"));
  const auto options = options_for(dir / "interrupted", dqn_study("ctrl-c"));
  EXPECT_EQ(wait_exit(start_command(whole, 1)), 0);

  // Ctrl-C in trial 1's run: exit status 130, the trial paused (still
  // RUNNING, never failed as stale) and its run checkpointed.
  const pid_t command = start_command(options, 1);
  ASSERT_TRUE(wait_for_run(options, 1)) << "trial 1 never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(command, SIGINT);
  EXPECT_EQ(wait_exit(command), 130);
  const auto paused = stored_trials(options, "ctrl-c");
  ASSERT_EQ(paused.size(), 2u) << "a trial started after the interrupt";
  EXPECT_EQ(paused[0].trial.state, TrialState::kComplete);
  EXPECT_EQ(paused[1].trial.state, TrialState::kRunning);
  EXPECT_TRUE(paused[1].paused);
  EXPECT_TRUE(fs::exists(options.out / "trials" / "1" / "seed_0" / "interrupted.json"));
  EXPECT_FALSE(fs::exists(options.out / "summary.json")) << "only a finished study has one";

  // The same command again, after the stale period: it resumes trial 1 from
  // its checkpoint and ends where the uninterrupted study did.
  std::this_thread::sleep_for(std::chrono::milliseconds(2100));
  EXPECT_EQ(wait_exit(start_command(options, 1)), 0);
  const auto resumed = stored_trials(options, "ctrl-c");
  EXPECT_EQ(outcomes(resumed), outcomes(stored_trials(whole, "ctrl-c")));
  EXPECT_EQ(resumed[1].id, paused[1].id) << "trial 1 was not resumed in place";
  const auto summary = nlohmann::json::parse(read_text_file(options.out / "summary.json"));
  const auto whole_summary = nlohmann::json::parse(read_text_file(whole.out / "summary.json"));
  EXPECT_EQ(summary["best_value"], whole_summary["best_value"]);
  EXPECT_EQ(summary["best_params"], whole_summary["best_params"]);
}

TEST(StudyMode_App, CtrlCReachesEveryWorkerOnceAndTheStudyLosesNoTrial) {
  // A terminal's Ctrl-C reaches the whole process group; the workers take
  // theirs from the command, once, and pause their trials. frozen_lake does
  // not resume: its paused trials' runs start again, to the same numbers.
  const auto dir = fresh_dir("ctrl_c_workers");
  const auto options = options_for(dir, lake_study("ctrl-c-workers", "slippery_8x8", 8));
  const pid_t command = start_command(options, 2);
  ASSERT_TRUE(wait_for_running(options, "ctrl-c-workers", 2)) << "no trial started";
  kill(-command, SIGINT);
  EXPECT_EQ(wait_exit(command), 130);
  int paused = 0;
  for (const auto& t : stored_trials(options, "ctrl-c-workers")) {
    EXPECT_NE(t.trial.state, TrialState::kFail) << "trial " << t.trial.number;
    paused += t.paused;
  }
  EXPECT_GE(paused, 1) << "no worker paused its trial";
  std::this_thread::sleep_for(std::chrono::milliseconds(2100));  // past the stale period
  EXPECT_EQ(wait_exit(start_command(options, 2)), 0);
  const auto trials = stored_trials(options, "ctrl-c-workers");
  expect_whole_study(trials, 8);
  for (const auto& t : trials) EXPECT_NE(t.trial.state, TrialState::kFail) << t.trial.number;
}
#endif

}  // namespace
}  // namespace rl::app::study
