#pragma once
// Pruners stop unpromising trials early, from the intermediate values trials
// report while they train (Trial::intermediate_values, by step). A study asks
// after each report: the rules below assume should_prune() is called once per
// reported step, as Optuna's trial.should_prune() is meant to be.
//
//   MedianPruner pruner;
//   trial.intermediate_values[step] = evaluation_return;
//   if (pruner.should_prune(trial, history, Direction::kMaximize)) ... stop, PRUNED

#include <cstdint>
#include <optional>
#include <vector>

#include "rl/study/trial.hpp"

namespace rl::study {

class Pruner {
 public:
  virtual ~Pruner() = default;

  /// Whether `trial`, which has just reported its latest intermediate value,
  /// should stop. `history` is the study's trials; an entry with the trial's own
  /// number is skipped, so the history may or may not include it.
  virtual bool should_prune(const Trial& trial, const std::vector<Trial>& history,
                            Direction direction) = 0;
};

/// Optuna's PercentilePruner / MedianPruner arguments, with their defaults.
struct PercentilePrunerOptions {
  /// No pruning until this many trials are COMPLETE.
  int n_startup_trials = 5;
  /// No pruning before this step (the first check is at step == n_warmup_steps).
  std::int64_t n_warmup_steps = 0;
  /// Checks every this many steps after the warm-up; a check whose step was not
  /// reported happens at the next reported step. >= 1.
  std::int64_t interval_steps = 1;
  /// No pruning unless at least this many COMPLETE trials reported at the step.
  int n_min_trials = 1;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Optuna's PercentilePruner: at a check, the trial's best intermediate value so
/// far (NaNs ignored; all NaN prunes) is compared with the given percentile of
/// the values COMPLETE trials reported at the trial's latest step (NaNs ignored,
/// numpy's linear interpolation). With percentile p the trial is kept while it is
/// no worse than the p-th percentile of those values counted from the best: for
/// minimisation it is pruned when best > percentile(values, p), for maximisation
/// when best < percentile(values, 100 - p). A tie is kept. RUNNING, PRUNED and
/// FAIL trials are not compared against.
class PercentilePruner : public Pruner {
 public:
  /// `percentile` in [0, 100]; throws std::invalid_argument otherwise.
  explicit PercentilePruner(double percentile, PercentilePrunerOptions options = {});

  bool should_prune(const Trial& trial, const std::vector<Trial>& history,
                    Direction direction) override;

  const PercentilePrunerOptions& options() const { return options_; }

 private:
  double percentile_;
  PercentilePrunerOptions options_;
};

/// Optuna's MedianPruner: PercentilePruner at 50 (Golovin et al., "Google Vizier",
/// KDD 2017, median stopping rule).
class MedianPruner : public PercentilePruner {
 public:
  explicit MedianPruner(PercentilePrunerOptions options = {}) : PercentilePruner(50.0, options) {}
};

/// Optuna's SuccessiveHalvingPruner arguments, with its defaults except the
/// reduction factor.
struct SuccessiveHalvingOptions {
  /// Steps before the first rung; nullopt is Optuna's "auto": the largest last
  /// step of the COMPLETE trials divided by 100 (at least 1), estimated at the
  /// first check after a trial completes, then kept. >= 1 when given.
  std::optional<std::int64_t> min_resource;
  /// Keep the best 1/reduction_factor at each rung; >= 2. 3 as in the ASHA
  /// paper's experiments (Optuna's default is 4).
  int reduction_factor = 3;
  /// Skips the first rungs: rung r sits at min_resource * rf^(rate + r); >= 0.
  int min_early_stopping_rate = 0;
  /// Prune until more than this many trials reached the rung; >= 0 (needs an
  /// explicit min_resource when > 0, as in Optuna).
  int bootstrap_count = 0;

  void validate() const;
};

/// Asynchronous successive halving (Li et al., "A System for Massively Parallel
/// Hyperparameter Tuning", MLSys 2020) as Optuna's SuccessiveHalvingPruner does
/// it: when a trial's latest report reaches a rung it has not passed (step >=
/// the rung's step), its value there competes with every other trial's value
/// at that rung; it goes on only if it is among the best
/// max(1, floor(count / rf)) of them (ties go on), checking each rung that report
/// reached; a NaN value prunes.
///
/// Optuna records each trial's value at a rung in the trial's system
/// attributes when it passes the check. Here the rungs are read off the
/// intermediate values instead, with no bookkeeping to store: a trial's value at
/// a rung is its value at the first reported step at or after the rung's step
/// (none if that value is NaN), and the rungs a trial has passed are those
/// reached by its reports before the latest. That is what Optuna records when
/// every report is checked, except for a pruned trial whose last report jumped
/// past several rungs at once: Optuna stops recording at the rung that pruned
/// it, this counts its value at all of them.
class SuccessiveHalvingPruner : public Pruner {
 public:
  explicit SuccessiveHalvingPruner(SuccessiveHalvingOptions options = {});

  bool should_prune(const Trial& trial, const std::vector<Trial>& history,
                    Direction direction) override;

  /// The minimum resource in use: the given one, or the estimate once made.
  std::optional<std::int64_t> min_resource() const { return min_resource_; }
  /// The step of rung `rung` (min_resource() must be known); saturates at the
  /// largest int64.
  std::int64_t rung_step(int rung) const;
  /// `trial`'s value at rung `rung`, if its reports reached it.
  std::optional<double> rung_value(const Trial& trial, int rung) const;

  const SuccessiveHalvingOptions& options() const { return options_; }

 private:
  SuccessiveHalvingOptions options_;
  std::optional<std::int64_t> min_resource_;
};

}  // namespace rl::study
