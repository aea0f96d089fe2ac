// The training harness on a scripted trainee (no torch, no env): the loop's
// budget, logs, greedy checks that stop a solved run and restore the best
// policy, the stop on a training mean, pruning through the callback, and a
// run stopped as if killed that resumes to the same summary.
#include "rl/training_run.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rl/checkpoint_folder.hpp"
#include "rl/files.hpp"
#include "rl/non_finite.hpp"
#include "rl/tensorboard.hpp"
#include "tests/support/scratch.hpp"
#include "tests/support/summary_warnings.hpp"

namespace rl {
namespace {

// Each advance() is 10 env steps and ends one episode whose return is the
// policy's "skill"; skill grows by one per advance, so greedy checks see the
// skill too, and keeping the best means keeping a skill value.
class ScriptedTrainee : public Trainee {
 public:
  explicit ScriptedTrainee(std::int64_t budget, double peak = 1e9) : budget_(budget), peak_(peak) {}

  void begin(std::uint64_t) override {}
  void advance() override {
    steps_ += 10;
    ++updates_;
    skill_ = std::min(skill_ + 1.0, peak_) - (steps_ > 400 ? 5.0 : 0.0);  // forgets past 400
    finished_ = {EpisodeRecord{skill_, 10, true}};
  }
  const std::vector<EpisodeRecord>& finished_episodes() const override { return finished_; }
  std::int64_t env_steps() const override { return steps_; }
  std::int64_t updates() const override { return updates_; }
  std::int64_t budget() const override { return budget_; }
  std::int64_t budget_used() const override { return steps_; }
  std::string budget_unit() const override { return "steps"; }
  std::vector<Metric> metrics() const override { return {{"skill", "charts/skill", skill_}}; }
  Evaluation greedy_check(int episodes, std::uint64_t) override {
    ++checks;
    Evaluation e;
    e.returns.assign(static_cast<std::size_t>(episodes), skill_);
    e.lengths.assign(static_cast<std::size_t>(episodes), 10);
    e.terminated.assign(static_cast<std::size_t>(episodes), 1);
    return e;
  }
  void keep_best() override { best_ = skill_; }
  void restore_best() override {
    if (best_) skill_ = *best_;
  }
  void save_best(const std::filesystem::path& dir) const override {
    if (best_) write_file_atomically(dir / "best.txt", std::to_string(*best_));
  }
  void load_best(const std::filesystem::path& dir) override {
    if (std::filesystem::exists(dir / "best.txt"))
      best_ = std::stod(read_text_file(dir / "best.txt"));
  }
  void export_policy(const std::filesystem::path& path) override {
    write_file_atomically(path, std::to_string(skill_));
  }
  Evaluation evaluate_policy_file(const std::filesystem::path& path, int episodes,
                                  std::uint64_t) override {
    Evaluation e;
    e.returns.assign(static_cast<std::size_t>(episodes), std::stod(read_text_file(path)));
    e.lengths.assign(static_cast<std::size_t>(episodes), 10);
    e.terminated.assign(static_cast<std::size_t>(episodes), 0);
    return e;
  }
  void save_checkpoint(const std::filesystem::path& dir,
                       const std::function<void(const std::filesystem::path&)>& extra) override {
    write_checkpoint_folder(dir, [&](const std::filesystem::path& tmp) {
      write_file_atomically(tmp / "state.txt", fmt::format("{} {} {}", steps_, updates_, skill_));
      extra(tmp);
    });
  }
  void load_checkpoint(const std::filesystem::path& dir) override {
    std::istringstream in(read_text_file(dir / "state.txt"));
    in >> steps_ >> updates_ >> skill_;
  }

  int checks = 0;
  double skill() const { return skill_; }

 private:
  std::int64_t budget_;
  double peak_;
  std::int64_t steps_ = 0, updates_ = 0;
  double skill_ = 0;
  std::optional<double> best_;
  std::vector<EpisodeRecord> finished_;
};

RunSetup setup_in(const std::string& name) {
  RunSetup setup;
  setup.app = "test";
  setup.title = "scripted";
  setup.run_dir = testing::scratch_path("training_run_test", name);
  std::filesystem::create_directories(setup.run_dir);
  setup.quiet = true;
  return setup;
}

TEST(TrainingRun_Unit, TrainsToTheBudgetAndWritesTheRunFolder) {
  ScriptedTrainee trainee(200);
  TrainingRunConfig config;
  config.eval_episodes = 3;
  const auto setup = setup_in("budget");
  const auto summary = TrainingRun(setup, config).train(trainee);
  EXPECT_EQ(summary["env_steps"], 200);
  EXPECT_EQ(summary["episodes"], 20);
  EXPECT_DOUBLE_EQ(summary["eval_mean_return"].get<double>(), 20.0) << "the exported policy";
  EXPECT_FALSE(summary["stopped_early"].get<bool>());
  for (const char* file : {"progress.csv", "summary.json", "policy.pt", "returns.png"}) {
    EXPECT_TRUE(std::filesystem::exists(setup.run_dir / file)) << file;
  }
  // One progress row per update (log_every 0), with the trainee's metric.
  std::ifstream csv(setup.run_dir / "progress.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("skill"), std::string::npos) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 20);
}

TEST(TrainingRun_Unit, APassingCheckStopsTheRun) {
  ScriptedTrainee trainee(1000);
  TrainingRunConfig config;
  config.check.episodes = 2;
  config.check.solved_return = 15;
  config.check.min_gap = 0;
  const auto summary = TrainingRun(setup_in("solved"), config).train(trainee);
  EXPECT_EQ(summary["env_steps"], 150) << "the first check at skill 15 passes";
  EXPECT_TRUE(summary["stopped_early"].get<bool>());
  EXPECT_EQ(trainee.checks, 1);
}

TEST(TrainingRun_Unit, AnUnsolvedRunShipsTheBestCheckedPolicy) {
  // Skill peaks at 30 and falls past 400 steps: the checks (from 25 on, every
  // 50 steps) keep 30, and the final check, far lower, loses to it.
  ScriptedTrainee trainee(500, /*peak=*/30);
  TrainingRunConfig config;
  config.check.episodes = 1;
  config.check.solved_return = 100;
  config.check.trigger_margin = 75;
  config.check.min_gap = 50;
  const auto summary = TrainingRun(setup_in("best"), config).train(trainee);
  EXPECT_DOUBLE_EQ(trainee.skill(), 30.0);
  EXPECT_DOUBLE_EQ(summary["eval_mean_return"].get<double>(), 30.0);
}

TEST(TrainingRun_Unit, StopsOnTheTrainingMean) {
  ScriptedTrainee trainee(1000);
  TrainingRunConfig config;
  config.stop_window = 5;
  config.stop_mean_return = 10;  // mean of 8..12 first reaches 10
  const auto summary = TrainingRun(setup_in("stop_mean"), config).train(trainee);
  EXPECT_EQ(summary["env_steps"], 120);
  EXPECT_TRUE(summary["stopped_at_train_mean"].get<bool>());
}

TEST(TrainingRun_Unit, TheStopRuleLooksEveryStopEveryEpisodes) {
  TrainingRunConfig config;
  config.stop_window = 2;
  config.stop_mean_return = 5;  // episode returns are 1, 2, 3, ...
  ScriptedTrainee every_episode(1000);
  EXPECT_EQ(TrainingRun(setup_in("stop1"), config).train(every_episode)["episodes"], 6);
  config.stop_every = 4;  // looks at episodes 4 (mean 3.5) and 8 (7.5)
  ScriptedTrainee every_fourth(1000);
  const auto summary = TrainingRun(setup_in("stop4"), config).train(every_fourth);
  EXPECT_EQ(summary["episodes"], 8);
  EXPECT_TRUE(summary["stopped_at_train_mean"].get<bool>());
}

TEST(TrainingRun_Unit, EpisodeLimitEndsARunThatCountsSteps) {
  TrainingRunConfig config;
  config.episode_limit = 3;
  ScriptedTrainee trainee(1000);
  const auto summary = TrainingRun(setup_in("episode_limit"), config).train(trainee);
  EXPECT_EQ(summary["episodes"], 3);
  EXPECT_EQ(summary["env_steps"], 30);
  EXPECT_FALSE(summary["stopped_at_train_mean"].get<bool>());
}

TEST(TrainingRun_Unit, EverySummaryKeyItAdvertisesIsANumber) {
  ScriptedTrainee trainee(100);
  TrainingRunConfig config;
  config.check.episodes = 1;
  const auto summary = TrainingRun(setup_in("keys"), config).train(trainee);
  for (const auto& key : TrainingRun::summary_keys()) {
    const auto dot = key.find('.');
    const auto& value = dot == std::string::npos
                            ? summary.at(key)
                            : summary.at(key.substr(0, dot)).at(key.substr(dot + 1));
    EXPECT_TRUE(value.is_number()) << key;
  }
}

TEST(TrainingRun_Unit, TheCheckCallbackCanPruneTheRun) {
  ScriptedTrainee trainee(1000);
  TrainingRunConfig config;
  config.check.episodes = 1;
  config.check.solved_return = 1000;
  config.check.trigger_margin = 1000;  // every update triggers a check
  config.check.min_gap = 0;
  std::vector<double> reported;
  RunCallbacks callbacks;
  callbacks.on_check = [&](double mean, std::int64_t) {
    reported.push_back(mean);
    return reported.size() < 3;  // a pruner that gives up after three reports
  };
  const auto summary = TrainingRun(setup_in("pruned"), config, callbacks).train(trainee);
  EXPECT_TRUE(summary["pruned"].get<bool>());
  EXPECT_EQ(summary["env_steps"], 30);
  EXPECT_EQ(reported, (std::vector<double>{1, 2, 3}));
}

TEST(TrainingRun_Unit, CheckEveryChecksAtMultiplesOfTheBudgetAndOnceAtTheEnd) {
  ScriptedTrainee trainee(95);  // steps of 10: the budget ends at 100
  TrainingRunConfig config;
  config.check.episodes = 1;
  config.check.every = 30;
  config.check.solved_return = 5;  // passes from the fifth step on, and does not stop
  config.check.stop_when_solved = false;
  std::vector<std::int64_t> checked_at;
  RunCallbacks callbacks;
  callbacks.on_check = [&](double, std::int64_t env_steps) {
    checked_at.push_back(env_steps);
    return true;
  };
  const auto summary = TrainingRun(setup_in("every"), config, callbacks).train(trainee);
  EXPECT_EQ(checked_at, (std::vector<std::int64_t>{30, 60, 90, 100}));
  EXPECT_EQ(summary["env_steps"], 100) << "a passing check did not stop the run";
  EXPECT_TRUE(summary["checks"]["solved"].get<bool>());
  EXPECT_EQ(summary["checks"]["solved_step"], 60) << "the first passing check, not the last";
  EXPECT_EQ(summary["checks"]["steps_to_solve"], 60);
  EXPECT_LE(summary["checks"]["seconds_to_solve"].get<double>(),
            summary["train_seconds"].get<double>());
}

/// A trainee whose envs hand it a NaN observation at step 100.
class BlowsUpTrainee : public ScriptedTrainee {
 public:
  using ScriptedTrainee::ScriptedTrainee;
  void advance() override {
    if (env_steps() == 100) throw NonFiniteStep("observation[2] of env 0", std::nan(""), 100);
    ScriptedTrainee::advance();
  }
};

TEST(TrainingRun_Unit, ANonFiniteObservationStopsTheRunThereAndShipsTheLastFinitePolicy) {
  BlowsUpTrainee trainee(300);
  TrainingRunConfig config;
  config.eval_episodes = 2;
  const auto setup = setup_in("non_finite_observation");
  const auto summary = TrainingRun(setup, config).train(trainee);
  EXPECT_EQ(summary["env_steps"], 100) << "stopped at the step that broke";
  std::string message;
  for (const auto& w : summary["warnings"]) {
    if (w["code"] == "non_finite") {
      message = w["message"].get<std::string>();
      EXPECT_EQ(w["step"], 100);
    }
  }
  EXPECT_NE(message.find("observation[2] of env 0 became nan at step 100"), std::string::npos)
      << summary["warnings"].dump(2);
  EXPECT_NE(message.find("the last whose numbers were finite"), std::string::npos) << message;
  // The policy kept before it, at a log row (skill = steps / 10), is the one shipped.
  EXPECT_TRUE(std::isfinite(summary["eval_mean_return"].get<double>()));
  EXPECT_GE(summary["eval_mean_return"].get<double>(), 1.0);
  EXPECT_LE(summary["eval_mean_return"].get<double>(), 10.0);
}

/// A trainee whose update leaves a NaN loss at step 130, between two log rows
/// (every 100 steps); `says_so`: its updates_finite() tells the run at once.
class DivergingTrainee : public ScriptedTrainee {
 public:
  DivergingTrainee(std::int64_t budget, bool says_so)
      : ScriptedTrainee(budget), says_so_(says_so) {}
  void advance() override {
    ScriptedTrainee::advance();
    if (env_steps() == 130) loss_ = std::nan("");
  }
  std::vector<Metric> metrics() const override {
    auto metrics = ScriptedTrainee::metrics();
    metrics.push_back({"loss", "losses/loss", loss_});
    return metrics;
  }
  bool updates_finite() const override { return !says_so_ || std::isfinite(loss_); }

 private:
  bool says_so_;
  double loss_ = 1.0;
};

TEST(TrainingRun_Unit, ALossGoneNonFiniteStopsTheRunAtItsUpdateOrElseAtTheNextRow) {
  for (const bool says_so : {true, false}) {
    DivergingTrainee trainee(1000, says_so);
    TrainingRunConfig config;
    config.eval_episodes = 2;
    config.log_every = 100;
    const auto setup = setup_in(says_so ? "nan_loss_at_update" : "nan_loss_at_row");
    const auto summary = TrainingRun(setup, config).train(trainee);
    const int stop = says_so ? 130 : 200;
    EXPECT_EQ(summary["env_steps"], stop) << says_so;
    const std::string message = testing::warning_message(summary, "non_finite");
    EXPECT_NE(message.find(fmt::format("loss became nan at step {}", stop)), std::string::npos)
        << summary["warnings"].dump(2);
    // The row that saw it is the last; the policy kept at the row of step 100 is shipped.
    const std::string progress = read_text_file(setup.run_dir / "progress.csv");
    EXPECT_NE(progress.find(fmt::format("\n{},", stop)), std::string::npos) << progress;
    EXPECT_EQ(summary["eval_mean_return"].get<double>(), 10.0) << says_so;
  }
}

TEST(TrainingRun_Unit, TheStepThatWentNonFiniteWritesNoCheckpoint) {
  DivergingTrainee trainee(1000, /*says_so=*/true);
  TrainingRunConfig config;
  config.eval_episodes = 2;
  config.log_every = 100;
  config.checkpoint_every = 65;  // written at step 70, then due at 130: the NaN step
  const auto setup = setup_in("nan_no_checkpoint");
  const auto summary = TrainingRun(setup, config).train(trainee);
  EXPECT_EQ(summary["env_steps"], 130);
  const std::string state = read_text_file(setup.run_dir / "checkpoint" / "state.txt");
  EXPECT_EQ(state.substr(0, state.find(' ')), "70") << "the checkpoint of step 70 must stay";
}

TEST(TrainingRun_Unit, AStoppedRunResumesToTheSameSummary) {
  TrainingRunConfig config;
  config.checkpoint_every = 50;
  config.check.episodes = 1;
  config.check.solved_return = 1000;
  config.check.trigger_margin = 990;
  config.check.min_gap = 30;
  ScriptedTrainee whole_trainee(300);
  const auto whole_setup = setup_in("whole");
  auto whole = TrainingRun(whole_setup, config).train(whole_trainee);

  auto setup = setup_in("killed");
  setup.stop_after = 170;
  ScriptedTrainee first(300);
  EXPECT_TRUE(TrainingRun(setup, config).train(first)["stopped"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(setup.run_dir / "summary.json"));
  setup.stop_after = 0;
  setup.resuming = true;
  ScriptedTrainee second(300);
  auto resumed = TrainingRun(setup, config).train(second);
  EXPECT_EQ(resumed["env_steps"], whole["env_steps"]);
  EXPECT_EQ(resumed["episodes"], whole["episodes"]);
  EXPECT_EQ(whole["checks"]["steps_to_solve"], whole["env_steps"])
      << "never solved: a run counts every step it spent";
  for (auto* summary : {&whole, &resumed}) {
    EXPECT_EQ((*summary)["checks"]["seconds_to_solve"], (*summary)["train_seconds"]);
    (*summary)["checks"].erase("seconds_to_solve");  // a timing
  }
  EXPECT_EQ(resumed["checks"], whole["checks"]);
  EXPECT_EQ(resumed["eval_mean_return"], whole["eval_mean_return"]);
  EXPECT_TRUE(resumed["resumed"].get<bool>());

  // One event file, going on from the checkpoint: the killed run's events
  // after it are gone, and the scalars are the whole run's, once each.
  auto scalars = [](const std::filesystem::path& run_dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(run_dir / "tensorboard")) {
      files.push_back(entry.path());
    }
    EXPECT_EQ(files.size(), 1u);
    std::vector<std::string> events;
    for (const auto& e : read_scalar_events(files.front())) {
      if (e.tag != "charts/SPS") events.push_back(fmt::format("{} {} {}", e.tag, e.step, e.value));
    }
    return events;
  };
  EXPECT_EQ(scalars(setup.run_dir), scalars(whole_setup.run_dir));
}

}  // namespace
}  // namespace rl

namespace rl {
namespace {

/// The videos and the no_video warning of a run asked to film one episode.
std::pair<nlohmann::json, std::string> filmed_run(Trainee& trainee, const std::string& name) {
  auto setup = setup_in(name);
  setup.video_episodes = 1;
  TrainingRunConfig config;
  config.eval_episodes = 2;
  const auto summary = TrainingRun(setup, config).train(trainee);
  const std::string warning = testing::warning_message(summary, "no_video");
  return {summary["videos"], warning};
}

TEST(TrainingRun_Unit, AVideoNobodyFilmedIsAWarningNotASilence) {
  // ScriptedTrainee plays no env: its evaluate_policy_file() never calls filmed().
  ScriptedTrainee trainee(20);
  const auto [videos, warning] = filmed_run(trainee, "unfilmed");
  EXPECT_TRUE(videos.empty());
  EXPECT_NE(warning.find("does not play its env through Trainee::filmed()"), std::string::npos)
      << warning;
}

/// An env that does not draw.
class Blind : public DiscreteEnv {
 public:
  Blind() : DiscreteEnv("Blind", Discrete(2), Discrete(2)) {}

 protected:
  void do_reset(std::optional<std::uint64_t>, int& observation) override { observation = 0; }
  StepStatus do_step(const int&, int& observation) override {
    observation = 1;
    return {1.0, true, false};
  }
};

/// Evaluates on Blind envs passed through filmed(), as a trainee should.
class BlindTrainee : public ScriptedTrainee {
 public:
  using ScriptedTrainee::ScriptedTrainee;
  Evaluation evaluate_policy_file(const std::filesystem::path&, int episodes,
                                  std::uint64_t seed) override {
    const auto env = filmed(std::unique_ptr<DiscreteEnv>(std::make_unique<Blind>()));
    return evaluate<int, int>(*env, episodes, seed, [](const int&) { return 0; });
  }
};

TEST(TrainingRun_Unit, AVideoOfAnEnvThatCannotDrawSaysWhy) {
  BlindTrainee trainee(20);
  const auto [videos, warning] = filmed_run(trainee, "blind");
  EXPECT_TRUE(videos.empty());
  EXPECT_NE(warning.find("Blind does not support render()"), std::string::npos) << warning;
}

}  // namespace
}  // namespace rl
