#include "rl/study/pruner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rl::study {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Trial make_trial(int number, TrialState state, std::map<std::int64_t, double> intermediate) {
  Trial trial;
  trial.number = number;
  trial.state = state;
  trial.intermediate_values = std::move(intermediate);
  if (state == TrialState::kComplete && !trial.intermediate_values.empty()) {
    trial.value = trial.intermediate_values.rbegin()->second;
  }
  return trial;
}

// Five COMPLETE trials that reported 1, 2, 3, 4, 5 at steps 0 to 3 (median 3).
std::vector<Trial> five_complete() {
  std::vector<Trial> history;
  for (int i = 0; i < 5; ++i) {
    const double v = i + 1.0;
    history.push_back(make_trial(i, TrialState::kComplete, {{0, v}, {1, v}, {2, v}, {3, v}}));
  }
  return history;
}

Trial running(std::map<std::int64_t, double> intermediate) {
  return make_trial(100, TrialState::kRunning, std::move(intermediate));
}

TEST(MedianPruner_Unit, WaitsForFiveCompleteTrials) {
  MedianPruner pruner;
  auto history = five_complete();
  const Trial bad = running({{0, 100.0}});
  EXPECT_TRUE(pruner.should_prune(bad, history, Direction::kMinimize));
  history.back().state = TrialState::kPruned;  // four complete ones only
  EXPECT_FALSE(pruner.should_prune(bad, history, Direction::kMinimize));
  history.back().state = TrialState::kRunning;
  EXPECT_FALSE(pruner.should_prune(bad, history, Direction::kMinimize));
  EXPECT_FALSE(pruner.should_prune(bad, {}, Direction::kMinimize));

  PercentilePrunerOptions none;
  none.n_startup_trials = 0;
  EXPECT_FALSE(
      MedianPruner(none).should_prune(bad, {}, Direction::kMinimize));  // nothing to compare
  EXPECT_FALSE(pruner.should_prune(running({}), five_complete(), Direction::kMinimize));
}

TEST(MedianPruner_Unit, ComparesTheBestValueSoFarWithTheMedianAtTheLatestStep) {
  MedianPruner pruner;
  const auto history = five_complete();
  const auto d = Direction::kMinimize;
  EXPECT_TRUE(pruner.should_prune(running({{0, 10}, {1, 10}, {2, 10}, {3, 3.5}}), history, d));
  EXPECT_FALSE(pruner.should_prune(running({{0, 10}, {1, 10}, {2, 10}, {3, 3.0}}), history, d))
      << "a tie with the median goes on";
  EXPECT_FALSE(pruner.should_prune(running({{0, 10}, {1, 10}, {2, 10}, {3, 2.5}}), history, d));
  // Optuna's rule: the trial's best value over all its steps, not its latest.
  EXPECT_FALSE(pruner.should_prune(running({{0, 1.0}, {3, 100.0}}), history, d));
}

TEST(MedianPruner_Unit, MaximizeFlipsTheComparison) {
  MedianPruner pruner;
  const auto history = five_complete();
  const auto d = Direction::kMaximize;
  EXPECT_TRUE(pruner.should_prune(running({{3, 2.9}}), history, d));
  EXPECT_FALSE(pruner.should_prune(running({{3, 3.0}}), history, d));
  EXPECT_FALSE(pruner.should_prune(running({{0, 9.0}, {3, 0.0}}), history, d));
  EXPECT_TRUE(pruner.should_prune(running({{0, 2.0}, {3, 0.0}}), history, d));
}

TEST(MedianPruner_Unit, OnlyCompleteTrialsSetTheMedian) {
  MedianPruner pruner;
  auto history = five_complete();
  for (int i = 0; i < 10; ++i) {
    history.push_back(make_trial(10 + i, TrialState::kPruned, {{3, -50.0}}));
    history.push_back(make_trial(30 + i, TrialState::kRunning, {{3, -50.0}}));
    history.push_back(make_trial(50 + i, TrialState::kFail, {{3, -50.0}}));
  }
  EXPECT_FALSE(pruner.should_prune(running({{3, 3.0}}), history, Direction::kMinimize));
  EXPECT_TRUE(pruner.should_prune(running({{3, 3.1}}), history, Direction::kMinimize));
  // The trial itself, if the history holds it, is not its own competitor.
  history.push_back(make_trial(100, TrialState::kComplete, {{3, 3.1}}));
  history.push_back(make_trial(101, TrialState::kComplete, {{3, 3.1}}));
  EXPECT_TRUE(pruner.should_prune(running({{3, 3.1}}), history, Direction::kMinimize));
}

TEST(MedianPruner_Unit, WarmUpStepsAndIntervals) {
  PercentilePrunerOptions options;
  options.n_warmup_steps = 2;
  MedianPruner warm(options);
  const auto history = five_complete();
  const auto d = Direction::kMinimize;
  EXPECT_FALSE(warm.should_prune(running({{0, 9}}), history, d));
  EXPECT_FALSE(warm.should_prune(running({{0, 9}, {1, 9}}), history, d));
  EXPECT_TRUE(warm.should_prune(running({{0, 9}, {1, 9}, {2, 9}}), history, d));

  // Checks at steps 0, 2, 4, ...; a check whose step was not reported happens at
  // the next reported one.
  options.n_warmup_steps = 0;
  options.interval_steps = 2;
  MedianPruner every_other(options);
  std::vector<Trial> long_history;
  for (int i = 0; i < 5; ++i) {
    std::map<std::int64_t, double> values;
    for (int step = 0; step < 10; ++step) values[step] = i + 1.0;
    long_history.push_back(make_trial(i, TrialState::kComplete, values));
  }
  EXPECT_TRUE(every_other.should_prune(running({{0, 9}}), long_history, d));
  EXPECT_FALSE(every_other.should_prune(running({{0, 9}, {1, 9}}), long_history, d));
  EXPECT_TRUE(every_other.should_prune(running({{0, 9}, {1, 9}, {2, 9}}), long_history, d));
  EXPECT_TRUE(every_other.should_prune(running({{0, 9}, {3, 9}}), long_history, d));  // late
  EXPECT_TRUE(every_other.should_prune(running({{0, 9}, {3, 9}, {4, 9}}), long_history, d))
      << "step 4 has a check of its own";
  EXPECT_FALSE(every_other.should_prune(running({{0, 9}, {4, 9}, {5, 9}}), long_history, d))
      << "step 4 took the check of steps 4 and 5";
}

TEST(MedianPruner_Unit, NeedsEnoughTrialsAtTheStep) {
  auto history = five_complete();
  history[0].intermediate_values[7] = 1.0;
  history[1].intermediate_values[7] = 1.0;
  PercentilePrunerOptions options;
  options.n_min_trials = 3;
  EXPECT_FALSE(
      MedianPruner(options).should_prune(running({{7, 5.0}}), history, Direction::kMinimize));
  history[2].intermediate_values[7] = 1.0;
  EXPECT_TRUE(
      MedianPruner(options).should_prune(running({{7, 5.0}}), history, Direction::kMinimize));
  // No complete trial reported at step 8: nothing to compare with.
  EXPECT_FALSE(MedianPruner().should_prune(running({{8, 5.0}}), history, Direction::kMinimize));
}

TEST(MedianPruner_Unit, NanValues) {
  MedianPruner pruner;
  auto history = five_complete();
  // The median ignores NaN: of 1, 2, 4, 5 it is 3 by linear interpolation.
  history[2].intermediate_values[3] = kNan;
  EXPECT_TRUE(pruner.should_prune(running({{3, 3.01}}), history, Direction::kMinimize));
  EXPECT_FALSE(pruner.should_prune(running({{3, 3.0}}), history, Direction::kMinimize));
  history[1].intermediate_values[3] = kNan;  // 1, 4, 5: median 4
  EXPECT_FALSE(pruner.should_prune(running({{3, 3.9}}), history, Direction::kMinimize));
  // A trial whose values are all NaN is pruned; one good value saves it.
  EXPECT_TRUE(pruner.should_prune(running({{0, kNan}, {3, kNan}}), history, Direction::kMinimize));
  EXPECT_FALSE(pruner.should_prune(running({{0, 0.5}, {3, kNan}}), history, Direction::kMinimize));
  // Every competitor NaN at the step: no verdict.
  for (auto& trial : history) trial.intermediate_values[3] = kNan;
  EXPECT_FALSE(pruner.should_prune(running({{3, 100.0}}), history, Direction::kMinimize));
}

TEST(PercentilePruner_Unit, InterpolatesLikeNumpy) {
  const auto history = five_complete();
  PercentilePruner quarter(25.0);
  // Minimise: keep the best 25 %: percentile 25 of 1..5 is 2.
  EXPECT_TRUE(quarter.should_prune(running({{0, 2.1}}), history, Direction::kMinimize));
  EXPECT_FALSE(quarter.should_prune(running({{0, 2.0}}), history, Direction::kMinimize));
  // Maximise: percentile 75, i.e. 4.
  EXPECT_TRUE(quarter.should_prune(running({{0, 3.9}}), history, Direction::kMaximize));
  EXPECT_FALSE(quarter.should_prune(running({{0, 4.0}}), history, Direction::kMaximize));
  PercentilePruner tenth(10.0);  // 1 + 0.4 * (2 - 1)
  EXPECT_TRUE(tenth.should_prune(running({{0, 1.41}}), history, Direction::kMinimize));
  EXPECT_FALSE(tenth.should_prune(running({{0, 1.4}}), history, Direction::kMinimize));
}

TEST(PercentilePruner_Unit, RefusesBadOptions) {
  EXPECT_THROW(PercentilePruner(101.0), std::invalid_argument);
  EXPECT_THROW(PercentilePruner(-1.0), std::invalid_argument);
  PercentilePrunerOptions options;
  options.interval_steps = 0;
  EXPECT_THROW(MedianPruner{options}, std::invalid_argument);
  options = {};
  options.n_min_trials = 0;
  EXPECT_THROW(MedianPruner{options}, std::invalid_argument);
  options = {};
  options.n_warmup_steps = -1;
  EXPECT_THROW(MedianPruner{options}, std::invalid_argument);
}

// Rungs at steps 1, 2, 4, 8, ... (min_resource 1, reduction factor 2).
SuccessiveHalvingPruner halving(int reduction_factor = 2, int rate = 0, int bootstrap = 0) {
  SuccessiveHalvingOptions options;
  options.min_resource = 1;
  options.reduction_factor = reduction_factor;
  options.min_early_stopping_rate = rate;
  options.bootstrap_count = bootstrap;
  return SuccessiveHalvingPruner(options);
}

TEST(SuccessiveHalvingPruner_Unit, RungsAndTheirValues) {
  const auto pruner = halving();
  EXPECT_EQ(pruner.rung_step(0), 1);
  EXPECT_EQ(pruner.rung_step(3), 8);
  EXPECT_EQ(halving(3, 2).rung_step(1), 27);
  EXPECT_EQ(pruner.rung_step(80), std::numeric_limits<std::int64_t>::max());
  // A trial's value at a rung: at the first reported step at or after it.
  const Trial trial = make_trial(0, TrialState::kComplete, {{0, 9}, {1, 1}, {3, 7}, {8, kNan}});
  EXPECT_EQ(pruner.rung_value(trial, 0), 1.0);
  EXPECT_EQ(pruner.rung_value(trial, 1), 7.0);           // step 2 not reported: step 3's
  EXPECT_EQ(pruner.rung_value(trial, 2), std::nullopt);  // step 8 is NaN
  EXPECT_EQ(pruner.rung_value(trial, 4), std::nullopt);
}

TEST(SuccessiveHalvingPruner_Unit, KeepsTheBestFractionAtARung) {
  std::vector<Trial> history;
  for (int i = 0; i < 3; ++i) {
    history.push_back(make_trial(i, TrialState::kComplete, {{0, 0}, {1, i + 1.0}}));
  }
  auto pruner = halving();
  const auto min = Direction::kMinimize;
  const auto max = Direction::kMaximize;
  // Before the first rung, nothing is judged.
  EXPECT_FALSE(pruner.should_prune(running({{0, 100.0}}), history, min));
  // Competing at rung 0: 1, 2, 3 and the trial; the best 4 / 2 = 2 go on.
  EXPECT_TRUE(pruner.should_prune(running({{1, 2.5}}), history, min));
  EXPECT_FALSE(pruner.should_prune(running({{1, 2.0}}), history, min)) << "ties go on";
  EXPECT_FALSE(pruner.should_prune(running({{1, 0.5}}), history, min));
  EXPECT_FALSE(pruner.should_prune(running({{1, 2.5}}), history, max));
  EXPECT_TRUE(pruner.should_prune(running({{1, 1.5}}), history, max));
  // Optuna's default reduction factor 4: of four, only the best goes on.
  auto quarter = halving(4);
  EXPECT_TRUE(quarter.should_prune(running({{1, 1.5}}), history, min));
  EXPECT_FALSE(quarter.should_prune(running({{1, 1.0}}), history, min));
  // Every state competes (Optuna reads the rung of every trial).
  history[2].state = TrialState::kPruned;
  history.push_back(make_trial(3, TrialState::kRunning, {{1, 0.1}}));
  EXPECT_TRUE(pruner.should_prune(running({{1, 1.5}}), history, min));  // 0.1, 1, 1.5, 2, 3
}

TEST(SuccessiveHalvingPruner_Unit, TheFirstTrialsAtARungGoOnOnlyIfBest) {
  auto pruner = halving(3);
  std::vector<Trial> history{make_trial(0, TrialState::kRunning, {{1, 5.0}})};
  // Alone at the rung: promoted. With one other (fewer than the reduction
  // factor), only if it is the best so far.
  EXPECT_FALSE(pruner.should_prune(running({{1, 7.0}}), {}, Direction::kMinimize));
  EXPECT_TRUE(pruner.should_prune(running({{1, 7.0}}), history, Direction::kMinimize));
  EXPECT_FALSE(pruner.should_prune(running({{1, 5.0}}), history, Direction::kMinimize));
}

TEST(SuccessiveHalvingPruner_Unit, JudgesOnlyRungsNewlyReached) {
  // Others at rung 0 (step 1): 1, 2, 3; at rung 1 (step 2): 5, 6.
  std::vector<Trial> history;
  history.push_back(make_trial(0, TrialState::kPruned, {{1, 1.0}}));
  history.push_back(make_trial(1, TrialState::kComplete, {{1, 2.0}, {2, 5.0}}));
  history.push_back(make_trial(2, TrialState::kComplete, {{1, 3.0}, {2, 6.0}}));
  auto pruner = halving();
  const auto min = Direction::kMinimize;
  // The trial passed rung 0 with 100 when it was alone there; at step 2 only
  // rung 1 is judged: 4 of 4, 5, 6 is the best one, promoted.
  EXPECT_FALSE(pruner.should_prune(running({{1, 100.0}, {2, 4.0}}), history, min));
  EXPECT_TRUE(pruner.should_prune(running({{1, 100.0}, {2, 5.5}}), history, min));
  // A report that jumps from step 0 to step 2 is judged at rungs 0 and 1 in turn.
  EXPECT_TRUE(pruner.should_prune(running({{0, 0.0}, {2, 4.0}}), {history[0], history[0]}, min));
  EXPECT_TRUE(pruner.should_prune(running({{0, 0.0}, {2, 2.5}}), history, min))
      << "best at rung 1 but not at rung 0 (1, 2, 2.5, 3)";
  // Nothing new since the last rung: no verdict.
  EXPECT_FALSE(pruner.should_prune(running({{2, 100.0}, {3, 100.0}}), history, min));
}

TEST(SuccessiveHalvingPruner_Unit, NanPrunesAtARungAndDoesNotCompete) {
  auto pruner = halving();
  std::vector<Trial> history;
  for (int i = 0; i < 3; ++i) history.push_back(make_trial(i, TrialState::kPruned, {{1, kNan}}));
  EXPECT_FALSE(pruner.should_prune(running({{0, kNan}}), history, Direction::kMinimize));
  EXPECT_TRUE(pruner.should_prune(running({{1, kNan}}), history, Direction::kMinimize));
  // The NaN trials are not competitors: alone, the trial goes on.
  EXPECT_FALSE(pruner.should_prune(running({{1, 1e9}}), history, Direction::kMinimize));
}

TEST(SuccessiveHalvingPruner_Unit, EarlyStoppingRateAndBootstrap) {
  auto late = halving(2, /*rate=*/1);  // rungs at 2, 4, ...
  std::vector<Trial> history{make_trial(0, TrialState::kComplete, {{1, 1.0}, {2, 1.0}})};
  EXPECT_FALSE(late.should_prune(running({{1, 9.0}}), history, Direction::kMinimize));
  EXPECT_TRUE(late.should_prune(running({{1, 9.0}, {2, 9.0}}), history, Direction::kMinimize));

  // Until more than bootstrap_count trials reached the rung, prune.
  auto bootstrap = halving(2, 0, /*bootstrap=*/2);
  EXPECT_TRUE(bootstrap.should_prune(running({{1, 0.0}}), history, Direction::kMinimize));
  history.push_back(make_trial(1, TrialState::kComplete, {{1, 2.0}}));
  EXPECT_FALSE(bootstrap.should_prune(running({{1, 0.0}}), history, Direction::kMinimize));
}

TEST(SuccessiveHalvingPruner_Unit, AutoMinResourceIsEstimatedOnceFromCompleteTrials) {
  SuccessiveHalvingOptions optuna_defaults;
  optuna_defaults.reduction_factor = 4;
  SuccessiveHalvingPruner pruner(optuna_defaults);  // auto, reduction factor 4
  std::vector<Trial> history{make_trial(0, TrialState::kRunning, {{0, 1.0}, {900, 1.0}})};
  EXPECT_FALSE(pruner.should_prune(running({{500, 9.0}}), history, Direction::kMinimize));
  EXPECT_EQ(pruner.min_resource(), std::nullopt);  // no complete trial yet
  history.push_back(make_trial(1, TrialState::kComplete, {{0, 1.0}, {450, 1.0}}));
  history.push_back(make_trial(2, TrialState::kComplete, {{0, 1.0}, {50, 1.0}}));
  // 450 / 100 = 4 steps: rungs at 4, 16, 64, 256.
  EXPECT_TRUE(pruner.should_prune(running({{4, 9.0}}), history, Direction::kMinimize));
  EXPECT_EQ(pruner.min_resource(), 4);
  EXPECT_EQ(pruner.rung_step(2), 64);
  history.push_back(make_trial(3, TrialState::kComplete, {{0, 1.0}, {10000, 1.0}}));
  pruner.should_prune(running({{4, 9.0}}), history, Direction::kMinimize);
  EXPECT_EQ(pruner.min_resource(), 4) << "kept, as Optuna keeps it";

  SuccessiveHalvingPruner short_runs;
  short_runs.should_prune(running({{0, 1.0}}), {history[2]}, Direction::kMinimize);
  EXPECT_EQ(short_runs.min_resource(), 1);  // 50 / 100 rounds to 0: at least 1
}

TEST(SuccessiveHalvingPruner_Unit, RefusesBadOptions) {
  SuccessiveHalvingOptions options;
  options.reduction_factor = 1;
  EXPECT_THROW(SuccessiveHalvingPruner{options}, std::invalid_argument);
  options = {};
  options.min_resource = 0;
  EXPECT_THROW(SuccessiveHalvingPruner{options}, std::invalid_argument);
  options = {};
  options.bootstrap_count = 1;  // needs an explicit min_resource
  EXPECT_THROW(SuccessiveHalvingPruner{options}, std::invalid_argument);
  options.min_resource = 1;
  EXPECT_NO_THROW(SuccessiveHalvingPruner{options});
  options.min_early_stopping_rate = -1;
  EXPECT_THROW(SuccessiveHalvingPruner{options}, std::invalid_argument);
}

}  // namespace
}  // namespace rl::study
