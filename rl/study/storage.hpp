#pragma once
// Where a study keeps its trials, so that several workers (processes on one
// machine, with SQLite; on several machines, with PostgreSQL) share one study, and a killed study
// continues where it stopped. Every state change is one transaction; a worker that dies leaves a
// RUNNING trial whose heartbeat goes stale, which the next worker fails and puts back in the queue
// with the same parameters, so no trial is lost or counted twice (Optuna's
// heartbeat_interval / fail_stale_trials with RetryFailedTrialCallback). A worker that is
// interrupted (Ctrl-C) with its trial's runs checkpointed pauses the trial instead: the next
// start_trial resumes it under its own number, so the study goes on as if never interrupted.
//
//   auto storage = open_storage("sqlite:///runs/study.db");   // or a file path, or postgresql://
//   const int study = storage->open_study("frozen-lake-alpha", Direction::kMaximize, spec);
//   storage->fail_stale_trials(study, /*stale_after_seconds=*/60);
//   auto trial = storage->start_trial(study, worker, budget, [&](const std::vector<Trial>& h) {
//     return sampler.sample(space, h, direction, rng);   // under the study's lock
//   });   // nullopt once the budget is reached
//   storage->report(trial->id, step, value);  storage->heartbeat(trial->id);
//   storage->finish(trial->id, TrialState::kComplete, value);
//
// Values: doubles are stored exactly (params and specs as JSON, whose numbers
// round-trip), save that with SQLite a value or intermediate value of -0.0 reads
// back 0.0 (SQLite keeps an integral REAL as an integer). SQLite cannot store NaN
// (it becomes NULL), and PostgreSQL is made to do the same, so the state says
// what a missing value means: a COMPLETE trial always has one, and reads back NaN if it
// was given NaN (samplers leave such trials out); a PRUNED trial given NaN, and a PRUNED or FAIL
// trial given no value, read back nullopt. An intermediate value of NaN reads back NaN. Turning a
// NaN objective into FAIL, as Optuna's tell() does, is the caller's choice, not the storage's.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/study/trial.hpp"

namespace rl::study {

/// A trial as stored: the plain Trial and what the storage adds.
struct StoredTrial {
  std::int64_t id = 0;   ///< unique in the storage
  Trial trial;           ///< number, state, params, intermediate values, value
  std::string worker;    ///< who runs (or ran) it, e.g. "host:pid"
  std::string run_dir;   ///< where its runs write, once known
  double started = 0;    ///< Unix seconds
  double finished = 0;   ///< Unix seconds; 0 while running
  double heartbeat = 0;  ///< Unix seconds of the worker's last sign of life
  /// The number of the failed trial whose parameters this one tries again.
  std::optional<int> retry_of;
  /// RUNNING, but handed back by an interrupted worker (pause()): nobody runs it
  /// until start_trial resumes it.
  bool paused = false;
  /// Set in what start_trial returns for a paused trial it resumed (whose
  /// runs may have checkpoints to go on from); false as read by trials().
  bool resumed = false;
};

/// A trial that is no longer RUNNING was reported on, heartbeaten or
/// finished: typically another worker failed it as stale, and its retry runs
/// elsewhere, so the caller should drop its result.
class TrialNotRunning : public std::logic_error {
  using std::logic_error::logic_error;
};

/// A storage object may be shared by the threads of one process (its calls are
/// serialised, e.g. a heartbeat thread beside the trial); each process opens
/// its own, and never carries one across fork().
class StudyStorage {
 public:
  virtual ~StudyStorage() = default;

  /// The study named `name`, created with `direction` and `spec` (the study
  /// file as JSON) if new. Joining an existing study needs the same direction
  /// and spec: otherwise std::invalid_argument says what differs.
  virtual int open_study(const std::string& name, Direction direction,
                         const nlohmann::json& spec) = 0;

  /// Starts the next trial of `study` in one transaction: the paused trial
  /// with the smallest number if there is one, resumed as it was (its id,
  /// number, parameters, intermediate values and start time; the budget is
  /// not asked, since it counted all along); else a queued retry (a stale
  /// trial's parameters); else the parameters `sample` returns given every
  /// trial so far. A new trial's number is one more than the largest so far.
  /// Returns nullopt, starting nothing, if `budget` trials are already
  /// COMPLETE, PRUNED or RUNNING (FAIL does not count: its retry does). `sample` runs inside the
  /// transaction and must not call the storage; an exception from it (e.g. GridExhausted) starts
  /// nothing and propagates. Throws std::invalid_argument for an unknown study or a negative
  /// budget.
  virtual std::optional<StoredTrial> start_trial(
      int study, const std::string& worker, int budget,
      const std::function<Params(const std::vector<Trial>& history)>& sample) = 0;

  /// Records an intermediate value (a step reported twice keeps the first, as
  /// Optuna does); a report is also a heartbeat. Throws TrialNotRunning if the
  /// trial is not RUNNING.
  virtual void report(std::int64_t trial_id, std::int64_t step, double value) = 0;
  /// Records the trial's run folder (in any state).
  virtual void set_run_dir(std::int64_t trial_id, const std::string& run_dir) = 0;
  /// The worker is alive: refreshes the trial's heartbeat. Throws
  /// TrialNotRunning if the trial is not RUNNING, which is how a worker that
  /// was presumed dead learns it.
  virtual void heartbeat(std::int64_t trial_id) = 0;
  /// Ends a RUNNING trial as COMPLETE (with `value`, required), PRUNED (with
  /// `value`, or else its last intermediate value, if any) or FAIL (no value).
  /// Throws TrialNotRunning (a std::logic_error) if it is not RUNNING (another
  /// worker already failed it as stale), std::invalid_argument for an unknown
  /// trial, a state of RUNNING, COMPLETE without a value or FAIL with one.
  virtual void finish(std::int64_t trial_id, TrialState state, std::optional<double> value) = 0;

  /// Hands a RUNNING trial back, for a worker that stops early (interrupted)
  /// having left its runs resumable: the trial stays RUNNING, so it still
  /// counts toward the budget, but it is never failed as stale; the next
  /// start_trial resumes it first. Throws TrialNotRunning if it is not RUNNING
  /// or already paused, std::invalid_argument for an unknown trial.
  virtual void pause(std::int64_t trial_id) = 0;

  /// Fails every RUNNING, unpaused trial of `study` whose heartbeat is older than
  /// `stale_after_seconds`, and queues its parameters for a retry (at most
  /// once per failed trial). A stale trial that was itself a retry is failed
  /// without another one (RetryFailedTrialCallback's max_retry=1), so
  /// parameters that kill their worker cannot loop forever; the budget then
  /// samples afresh. Returns the numbers of the trials it failed.
  virtual std::vector<int> fail_stale_trials(int study, double stale_after_seconds) = 0;

  /// Every trial of `study`, by number.
  virtual std::vector<StoredTrial> trials(int study) const = 0;
};

/// How long a SQLite call waits for another worker's transaction before it
/// throws; transactions here last milliseconds, so this is only reached when
/// something holds the database (e.g. a `sqlite3` shell in a transaction).
inline constexpr double kSqliteBusyTimeoutSeconds = 60;

/// SQLite storage in `path` (the file is created if missing, its folder must
/// exist): WAL journal, a busy timeout of kSqliteBusyTimeoutSeconds, one
/// transaction per state change. Throws std::runtime_error naming the file and
/// SQLite's message, also for a database that is not a study storage or was
/// written by a newer schema.
std::unique_ptr<StudyStorage> open_sqlite_storage(const std::string& path);

/// PostgreSQL storage in the database `url` names, in libpq's forms
/// ("postgresql://user:password@host:port/database?sslmode=...", or
/// "host=... dbname=..."); the database must exist (createdb), the schema is
/// created in it if it has no tables. Each call is one transaction; writers take
/// one advisory lock, readers a REPEATABLE READ snapshot. A connection lost
/// between calls (a server restart, a network break) is opened again by the
/// next call; a call it breaks in the middle fails, and changes nothing. Throws
/// std::runtime_error naming the URL (its password hidden) and the server's
/// message, also for a database that holds other tables or a newer schema.
std::unique_ptr<StudyStorage> open_postgres_storage(const std::string& url);

/// Opens the storage a URL names, with SQLAlchemy's (and so Optuna's) rules:
/// "sqlite:///rel/path.db" (three slashes) is relative to the working folder,
/// "sqlite:////abs/path.db" (four) absolute, and a plain file path opens
/// SQLite too; "postgresql://...", "postgres://..." and SQLAlchemy's
/// "postgresql+driver://..." open PostgreSQL. Throws std::invalid_argument
/// naming the URL for any other scheme, a host ("sqlite://host/x"), no path,
/// ":memory:" or a query ("?...") in a SQLite URL.
std::unique_ptr<StudyStorage> open_storage(const std::string& url);

}  // namespace rl::study
