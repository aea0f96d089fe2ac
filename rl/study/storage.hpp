#pragma once
// Where a study keeps its trials, so that several workers (processes on one
// machine with SQLite, on several with PostgreSQL) share one study, and a
// killed study continues where it stopped. Every state change is one
// transaction; a worker that dies leaves a RUNNING trial whose heartbeat goes
// stale, which the next worker fails and puts back in the queue with the same
// parameters, so no trial is lost or counted twice (Optuna's
// heartbeat_interval / fail_stale_trials with RetryFailedTrialCallback).
//
//   auto storage = open_storage("sqlite:///path/study.db");   // or a file path
//   const int study = storage->open_study("frozen-lake-alpha", Direction::kMaximize, spec);
//   auto trial = storage->start_trial(study, worker, [&](const std::vector<Trial>& history) {
//     return sampler.sample(space, history, direction, rng);   // under the study's lock
//   });
//   storage->report(trial->id, step, value);  storage->heartbeat(trial->id);
//   storage->finish(trial->id, TrialState::kComplete, value);

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rl/study/trial.hpp"

namespace rl::study {

/// A trial as stored: the plain Trial and what the storage adds.
struct StoredTrial {
  std::int64_t id = 0;  ///< unique in the storage
  Trial trial;          ///< number, state, params, intermediate values, value
  std::string worker;   ///< who runs (or ran) it, e.g. "host:pid"
  std::string run_dir;  ///< where its runs write, once known
  double started = 0;   ///< Unix seconds
  double finished = 0;  ///< Unix seconds; 0 while running
  double heartbeat = 0;  ///< Unix seconds of the worker's last sign of life
  /// The number of the failed trial whose parameters this one tries again.
  std::optional<int> retry_of;
};

class StudyStorage {
 public:
  virtual ~StudyStorage() = default;

  /// The study named `name`, created with `direction` and `spec` (the study
  /// file as JSON) if new. Joining an existing study needs the same direction
  /// and spec: otherwise std::invalid_argument says what differs.
  virtual int open_study(const std::string& name, Direction direction,
                         const nlohmann::json& spec) = 0;

  /// Starts the next trial of `study` in one transaction: a queued retry (a
  /// stale trial's parameters) if there is one, else the parameters `sample`
  /// returns given every trial so far. Its number is one more than the
  /// largest so far. Returns nullopt, starting nothing, if `budget` trials
  /// are already COMPLETE, PRUNED or RUNNING (FAIL does not count: its retry
  /// does).
  virtual std::optional<StoredTrial> start_trial(
      int study, const std::string& worker, int budget,
      const std::function<Params(const std::vector<Trial>& history)>& sample) = 0;

  /// Records an intermediate value (a step reported twice keeps the first, as Optuna does).
  virtual void report(std::int64_t trial_id, std::int64_t step, double value) = 0;
  /// Records the trial's run folder.
  virtual void set_run_dir(std::int64_t trial_id, const std::string& run_dir) = 0;
  /// The worker is alive: refreshes the trial's heartbeat.
  virtual void heartbeat(std::int64_t trial_id) = 0;
  /// Ends a RUNNING trial as COMPLETE (with `value`), PRUNED (with its last
  /// intermediate value, if any) or FAIL. Throws std::logic_error if it is not
  /// RUNNING (another worker already failed it as stale).
  virtual void finish(std::int64_t trial_id, TrialState state, std::optional<double> value) = 0;

  /// Fails every RUNNING trial of `study` whose heartbeat is older than
  /// `stale_after_seconds`, and queues its parameters for a retry (at most
  /// once per failed trial). Returns the numbers of the trials it failed.
  virtual std::vector<int> fail_stale_trials(int study, double stale_after_seconds) = 0;

  /// Every trial of `study`, by number.
  virtual std::vector<StoredTrial> trials(int study) const = 0;
};

/// SQLite storage in `path` (created if missing): WAL journal, a busy timeout,
/// one transaction per state change. Throws std::runtime_error naming the file.
std::unique_ptr<StudyStorage> open_sqlite_storage(const std::string& path);

/// "sqlite:///abs/path.db", "sqlite:///rel.db" or a plain file path opens SQLite;
/// "postgresql://..." needs the PostgreSQL storage, refused with a clear error
/// until it is built. Throws std::invalid_argument for other URLs.
std::unique_ptr<StudyStorage> open_storage(const std::string& url);

}  // namespace rl::study
