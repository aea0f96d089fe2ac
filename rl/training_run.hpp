#pragma once
// The training harness every app drives, and the hyperparameter study runs
// in-process: the run folder's logs (progress.csv, TensorBoard events, the
// console progress line), checkpoints and --resume / --stop-after, greedy
// checks that stop a solved run and keep the best policy, the workshop's stop
// on a training mean, the policy export and its evaluation from the saved
// file, diagnostics, the returns plot and summary.json.
//
//   TrainingRun run(setup, config);
//   const nlohmann::json summary = run.train(trainee);   // rl/trainee.hpp
//
// An app makes the envs and the agent, wraps them as a Trainee, and adds its
// own fields and plots with the callbacks. Torch-free: the agent's tensors stay
// behind the Trainee.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rl/csv_log.hpp"
#include "rl/diagnostic_rules.hpp"
#include "rl/greedy_checks.hpp"
#include "rl/tensorboard.hpp"
#include "rl/trainee.hpp"

namespace rl {

class Config;

/// The harness's own settings, bound at the top level of an app's config.
struct TrainingRunConfig {
  int eval_episodes = 100;            ///< evaluation episodes of the saved policy
  std::int64_t checkpoint_every = 0;  ///< env steps between checkpoints (0 = none)
  /// Progress rows every this many env steps (episodes where the budget counts
  /// episodes: REINFORCE, tabular agents); 0 = a row every advance().
  std::int64_t log_every = 0;
  /// Stop once the mean training return of the last stop_window episodes
  /// reaches stop_mean_return (the workshop's "solved" rule); 0 = off.
  int stop_window = 0;
  double stop_mean_return = 200;
  /// Training episodes between applications of that rule (the workshop's 50:
  /// it looks at the mean only every 50 episodes).
  int stop_every = 1;
  /// Stop after this many training episodes, whatever the budget (0 = off): the
  /// workshop's "train for 200 episodes" on an agent that counts env steps.
  /// With several envs the run may end a few episodes past it.
  std::int64_t episode_limit = 0;
  /// Greedy checks (off unless check.episodes > 0): stop at the first check
  /// that passes, otherwise ship the best-checked policy.
  GreedyCheckConfig check;

  void bind(Config& config);
  void validate() const;
};

/// Who runs, where, and how it reports.
struct RunSetup {
  std::string app;    ///< "cartpole_dqn": the progress line and messages
  std::string title;  ///< "CartPole-v1 DQN": plots and the printed report
  std::filesystem::path run_dir;
  std::uint64_t seed = 0;  ///< a resumed run takes its checkpoint's
  bool resuming = false;   ///< continue from run_dir/checkpoint
  /// Whether the app can resume this run (--resume): an interrupted run then
  /// leaves a checkpoint, and says "resumable" in interrupted.json.
  bool resumable = true;
  std::int64_t stop_after = 0;  ///< stop as if killed after this many env steps (0 = never)
  int plot_window = 100;        ///< episodes in the returns plot's moving average
  /// returns.png; off where returns are only 0 or 1 (a goal reached or not), which
  /// plot as a solid band: such an app plots its success rate instead.
  bool returns_plot = true;
  int threads = 1;                                ///< reported only: the app sets them
  std::string evaluation_kind = "deterministic";  ///< "greedy" for value-based agents
  bool quiet = false;  ///< no progress line and no printed report (in-process trials)
  bool plots = true;   ///< returns.png (and the app's own plots, which check it too)
  /// Film the first this many episodes of the final evaluation into
  /// run_dir/videos (Trainee::film_evaluations); 0 = none.
  int video_episodes = 0;
};

/// What the run has seen, for the callbacks.
struct RunHistory {
  const std::vector<double>& episode_returns;
  const std::vector<double>& episode_end_steps;
  const CsvLog& progress;
};

struct RunCallbacks {
  /// After every greedy check, with its mean return and the env step: an
  /// intermediate value for a pruner. Return false to stop training there
  /// ("pruned" in the summary); the policy is still exported and evaluated.
  std::function<bool(double check_mean, std::int64_t env_steps)> on_check;
  /// Adds the app's own fields to summary.json and writes the app's own
  /// plots; `history` is null when a policy was only evaluated.
  std::function<void(nlohmann::json& summary, const RunHistory* history)> on_finish;
};

class TrainingRun {
 public:
  TrainingRun(RunSetup setup, TrainingRunConfig config, RunCallbacks callbacks = {});

  /// Trains `trainee` to the end of its budget (or a passing check, or the
  /// stop mean, or a pruning callback), exports and evaluates the policy, and
  /// writes the run folder; returns summary.json's content. With stop_after it
  /// stops like a kill instead and returns {"stopped": true}, writing nothing
  /// more than the last checkpoint.
  nlohmann::json train(Trainee& trainee);
  /// The numeric keys of every summary train() returns (nested ones dotted:
  /// "checks.steps_to_solve"), for a study's objective. checks.solved_step
  /// (-1 when no check passed) is left out: minimised, it would favour runs
  /// that never solve; checks.steps_to_solve counts those at what they spent.
  static std::vector<std::string> summary_keys();
  /// Evaluates a policy file without training; writes and returns the summary.
  nlohmann::json evaluate_only(Trainee& trainee, const std::filesystem::path& policy);

 private:
  nlohmann::json evaluate_and_report(Trainee& trainee, const std::filesystem::path& policy,
                                     bool trained);
  /// Warnings go to the console as they are given (unless quiet), and to
  /// TensorBoard as text while its file is open.
  void report_warnings_as_they_come();
  /// Stops the run at the first metric that is NaN or infinite, with a
  /// warning that names it, the step, and the policy that will be shipped.
  void stop_if_not_finite(const std::vector<Metric>& metrics, std::int64_t steps, bool checked);
  /// The non_finite warning: `quantity` became `value` at env step `steps`;
  /// the run stops there; `advice` says what to try.
  void stop_for_non_finite(const std::string& quantity, double value, std::int64_t steps,
                           bool checked, const std::string& advice);
  /// Keeps the current policy (Trainee::keep_best) as the one to ship if a
  /// later metric goes NaN, unless one was kept too recently.
  void keep_finite_policy(Trainee& trainee, double seconds);
  /// Feeds a progress row to the rules.
  void observe_row(const std::vector<double>& row);
  /// The return the run aims for: the checks' solved_return where a passing
  /// check stops the run, or the stop rule's mean; NaN when it has neither.
  double target() const;

  RunSetup setup_;
  TrainingRunConfig config_;
  RunCallbacks callbacks_;
  // What train() collected, for the report.
  std::vector<double> returns_, end_steps_;
  std::optional<CsvLog> progress_;
  nlohmann::json checks_ = nlohmann::json::object();
  double train_seconds_ = 0;
  bool stopped_early_ = false, stopped_at_mean_ = false, pruned_ = false, non_finite_ = false;
  Diagnostics diagnostics_;
  DiagnosticRules rules_;
  std::optional<TensorBoardWriter> tensorboard_;
  std::size_t scanned_ = 0;           ///< episodes observe_row() has looked at
  std::int64_t last_good_step_ = -1;  ///< the step of the last finite policy kept
  std::int64_t next_keep_ = 0;        ///< budget used at which to keep the next
  double keep_seconds_ = 0;           ///< time spent keeping them
  double best_return_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace rl
