// StudyStorage on one SQLite file shared by the worker processes of a machine.
// The schema follows Optuna's RDB storage in spirit (studies, trials,
// intermediate values, and a queue of parameters to retry) but is our own:
//
//   studies(study_id, name UNIQUE, direction, spec JSON, created)
//   trials(trial_id, study_id, number, state, params JSON, value, worker,
//          run_dir, started, finished, heartbeat, retry_of, UNIQUE(study_id, number))
//   intermediate_values(trial_id, step, value, PRIMARY KEY(trial_id, step))
//   retry_queue(study_id, failed_number, params JSON, taken, UNIQUE(study_id, failed_number))
//
// PRAGMA user_version holds the schema version. Every write is a BEGIN IMMEDIATE
// transaction: it takes SQLite's one write lock up front (waiting up to the busy
// timeout), so a transaction never reads, then finds it cannot write; in WAL mode
// readers go on meanwhile. Times are Unix seconds. A double bound to a REAL
// column reads back bit for bit except -0.0, which SQLite stores as the
// integer 0 (a REAL column keeps integral values as integers); NaN becomes NULL.

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "rl/study/storage.hpp"

namespace rl::study {
namespace {

constexpr int kSchemaVersion = 1;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kSchema = R"sql(
CREATE TABLE studies(
  study_id INTEGER PRIMARY KEY,
  name TEXT UNIQUE NOT NULL,
  direction TEXT NOT NULL CHECK(direction IN ('minimize', 'maximize')),
  spec TEXT NOT NULL,
  created REAL NOT NULL);
CREATE TABLE trials(
  trial_id INTEGER PRIMARY KEY,
  study_id INTEGER NOT NULL REFERENCES studies(study_id),
  number INTEGER NOT NULL,
  state TEXT NOT NULL CHECK(state IN ('RUNNING', 'COMPLETE', 'PRUNED', 'FAIL')),
  params TEXT NOT NULL,
  value REAL,
  worker TEXT NOT NULL,
  run_dir TEXT NOT NULL DEFAULT '',
  started REAL NOT NULL,
  finished REAL,
  heartbeat REAL NOT NULL,
  retry_of INTEGER,
  UNIQUE(study_id, number));
CREATE INDEX trials_by_state ON trials(study_id, state);
CREATE TABLE intermediate_values(
  trial_id INTEGER NOT NULL REFERENCES trials(trial_id),
  step INTEGER NOT NULL,
  value REAL,
  PRIMARY KEY(trial_id, step));
CREATE TABLE retry_queue(
  study_id INTEGER NOT NULL REFERENCES studies(study_id),
  failed_number INTEGER NOT NULL,
  params TEXT NOT NULL,
  taken INTEGER NOT NULL DEFAULT 0,
  UNIQUE(study_id, failed_number));
)sql";

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string params_to_json(const Params& params) { return nlohmann::json(params).dump(); }

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};

/// One open database file; every error it throws names the file.
class Database {
 public:
  explicit Database(std::string path) : path_(std::move(path)) {
    sqlite3* db = nullptr;
    const int rc =
        sqlite3_open_v2(path_.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    db_.reset(db);  // closed even when opening failed
    if (rc != SQLITE_OK) {
      throw std::runtime_error(fmt::format("SQLite storage {}: cannot open: {}", path_,
                                           db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
    }
    sqlite3_extended_result_codes(db, 1);
  }

  sqlite3* get() const { return db_.get(); }
  const std::string& path() const { return path_; }

  /// Throws std::runtime_error: "SQLite storage <file>: <what>: <SQLite's message>".
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(
        fmt::format("SQLite storage {}: {}: {}", path_, what, sqlite3_errmsg(db_.get())));
  }

  /// Runs SQL that binds no values (schema, pragmas, BEGIN/COMMIT); an error
  /// names `what`, or else the SQL.
  void exec(const char* sql, const char* what = nullptr) const {
    if (sqlite3_exec(db_.get(), sql, nullptr, nullptr, nullptr) != SQLITE_OK)
      fail(what ? what : sql);
  }

 private:
  std::string path_;
  std::unique_ptr<sqlite3, DatabaseCloser> db_;
};

/// A prepared statement; values are bound by position (1-based, as SQLite counts).
class Statement {
 public:
  Statement(const Database& db, const char* sql) : db_(db), sql_(sql) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db.get(), sql, -1, &statement, nullptr) != SQLITE_OK) {
      db.fail(std::string("cannot prepare ") + sql);
    }
    statement_.reset(statement);
  }

  Statement& bind_int(int index, std::int64_t value) {
    return check_bind(sqlite3_bind_int64(statement_.get(), index, value));
  }
  /// NaN is bound as NULL explicitly (SQLite would do so anyway).
  Statement& bind_double(int index, double value) {
    if (std::isnan(value)) return bind_null(index);
    return check_bind(sqlite3_bind_double(statement_.get(), index, value));
  }
  Statement& bind_optional(int index, std::optional<double> value) {
    return value ? bind_double(index, *value) : bind_null(index);
  }
  Statement& bind_text(int index, const std::string& value) {
    return check_bind(sqlite3_bind_text(statement_.get(), index, value.data(),
                                        static_cast<int>(value.size()), SQLITE_TRANSIENT));
  }
  Statement& bind_null(int index) { return check_bind(sqlite3_bind_null(statement_.get(), index)); }

  /// Steps once: true with a row to read, false when done.
  bool step() {
    const int rc = sqlite3_step(statement_.get());
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    db_.fail(sql_);
  }
  /// Runs a statement that returns no rows.
  void run() {
    while (step()) {
    }
  }

  bool is_null(int column) const {
    return sqlite3_column_type(statement_.get(), column) == SQLITE_NULL;
  }
  std::int64_t int_at(int column) const { return sqlite3_column_int64(statement_.get(), column); }
  double double_at(int column) const { return sqlite3_column_double(statement_.get(), column); }
  /// NULL reads as NaN.
  double double_or_nan_at(int column) const { return is_null(column) ? kNan : double_at(column); }
  std::string text_at(int column) const {
    const auto* text = sqlite3_column_text(statement_.get(), column);
    const int size = sqlite3_column_bytes(statement_.get(), column);
    return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size))
                : std::string();
  }

 private:
  Statement& check_bind(int rc) {
    if (rc != SQLITE_OK) db_.fail(std::string("cannot bind a value in ") + sql_);
    return *this;
  }

  const Database& db_;
  const char* sql_;
  std::unique_ptr<sqlite3_stmt, StatementFinalizer> statement_;
};

/// BEGIN on construction, ROLLBACK on destruction unless commit() ran (so an
/// exception anywhere inside, the sampler's included, leaves nothing behind).
class Transaction {
 public:
  enum class Kind {
    kRead,   ///< BEGIN: one consistent snapshot for several reads
    kWrite,  ///< BEGIN IMMEDIATE: the write lock, taken before anything is read
  };

  Transaction(const Database& db, Kind kind) : db_(db) {
    db_.exec(kind == Kind::kWrite ? "BEGIN IMMEDIATE" : "BEGIN");
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() {
    if (open_) sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }

  void commit() {
    db_.exec("COMMIT");
    open_ = false;
  }

 private:
  const Database& db_;
  bool open_ = true;
};

/// The first few places where two specs differ, e.g. "/params/lr/high (stored
/// 0.1, given 0.2)".
std::string spec_differences(const nlohmann::json& stored, const nlohmann::json& given) {
  constexpr std::size_t kShown = 3;
  const auto patch = nlohmann::json::diff(stored, given);
  std::string text;
  for (std::size_t i = 0; i < patch.size() && i < kShown; ++i) {
    const auto& op = patch[i];
    const std::string path = op.at("path").get<std::string>();
    const std::string shown = path.empty() ? "the whole spec" : path;
    const std::string kind = op.at("op").get<std::string>();
    if (!text.empty()) text += ", ";
    if (kind == "add") {
      text += fmt::format("{} (given {}, not stored)", shown, op.at("value").dump());
    } else if (kind == "remove") {
      text += fmt::format("{} (stored {}, not given)", shown,
                          stored.at(nlohmann::json::json_pointer(path)).dump());
    } else {
      text +=
          fmt::format("{} (stored {}, given {})", shown,
                      stored.at(nlohmann::json::json_pointer(path)).dump(), op.at("value").dump());
    }
  }
  if (patch.size() > kShown) text += fmt::format(" and {} more", patch.size() - kShown);
  return text;
}

class SqliteStorage : public StudyStorage {
 public:
  explicit SqliteStorage(const std::string& path) : db_(path) {
    sqlite3_busy_timeout(db_.get(), static_cast<int>(kSqliteBusyTimeoutSeconds * 1000));
    use_wal_journal();
    db_.exec("PRAGMA foreign_keys=ON");
    create_or_check_schema();
  }

  int open_study(const std::string& name, Direction direction,
                 const nlohmann::json& spec) override {
    if (name.empty()) throw std::invalid_argument("a study needs a name, got an empty one");
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    Statement find(db_, "SELECT study_id, direction, spec FROM studies WHERE name = ?1");
    find.bind_text(1, name);
    if (find.step()) {
      const int id = static_cast<int>(find.int_at(0));
      const std::string stored_direction = find.text_at(1);
      if (stored_direction != to_string(direction)) {
        throw std::invalid_argument(fmt::format(
            "study '{}' in {} is to {}, not {}: a worker joining it needs the same direction", name,
            db_.path(), stored_direction, to_string(direction)));
      }
      const auto stored_spec = parse_json(find.text_at(2), "the spec of study '" + name + "'");
      if (stored_spec != spec) {
        throw std::invalid_argument(fmt::format(
            "study '{}' in {} was created with another spec; it differs at {}. A new spec "
            "needs a new study name",
            name, db_.path(), spec_differences(stored_spec, spec)));
      }
      transaction.commit();
      return id;
    }
    Statement insert(db_,
                     "INSERT INTO studies(name, direction, spec, created) VALUES(?1, ?2, ?3, ?4)");
    insert.bind_text(1, name)
        .bind_text(2, to_string(direction))
        .bind_text(3, spec.dump())
        .bind_double(4, now_seconds())
        .run();
    const auto id = sqlite3_last_insert_rowid(db_.get());
    transaction.commit();
    return static_cast<int>(id);
  }

  std::optional<StoredTrial> start_trial(
      int study, const std::string& worker, int budget,
      const std::function<Params(const std::vector<Trial>& history)>& sample) override {
    if (budget < 0) throw std::invalid_argument(fmt::format("budget {} is negative", budget));
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    require_study(study);

    Statement counted(db_,
                      "SELECT COUNT(*) FROM trials WHERE study_id = ?1 "
                      "AND state IN ('COMPLETE', 'PRUNED', 'RUNNING')");
    counted.bind_int(1, study).step();
    if (counted.int_at(0) >= budget) return std::nullopt;  // rolls back: nothing was written

    Statement next(db_, "SELECT COALESCE(MAX(number) + 1, 0) FROM trials WHERE study_id = ?1");
    next.bind_int(1, study).step();

    StoredTrial started;
    started.trial.number = static_cast<int>(next.int_at(0));
    started.worker = worker;

    std::optional<std::string> retry_params;
    {
      Statement retry(db_,
                      "SELECT failed_number, params FROM retry_queue "
                      "WHERE study_id = ?1 AND taken = 0 ORDER BY failed_number LIMIT 1");
      if (retry.bind_int(1, study).step()) {
        started.retry_of = static_cast<int>(retry.int_at(0));
        retry_params = retry.text_at(1);
      }
    }
    if (started.retry_of) {
      started.trial.params = parse_params(*retry_params, *started.retry_of);
      Statement take(db_,
                     "UPDATE retry_queue SET taken = 1 WHERE study_id = ?1 AND failed_number = ?2");
      take.bind_int(1, study).bind_int(2, *started.retry_of).run();
    } else {
      std::vector<Trial> history;
      for (auto& stored : load_trials(study)) history.push_back(std::move(stored.trial));
      started.trial.params = sample(history);  // under the write lock: nobody else samples now
    }

    started.started = started.heartbeat = now_seconds();
    Statement insert(db_,
                     "INSERT INTO trials(study_id, number, state, params, worker, started, "
                     "heartbeat, retry_of) VALUES(?1, ?2, 'RUNNING', ?3, ?4, ?5, ?5, ?6)");
    insert.bind_int(1, study)
        .bind_int(2, started.trial.number)
        .bind_text(3, params_to_json(started.trial.params))
        .bind_text(4, worker)
        .bind_double(5, started.started);
    if (started.retry_of) {
      insert.bind_int(6, *started.retry_of);
    } else {
      insert.bind_null(6);
    }
    insert.run();
    started.id = sqlite3_last_insert_rowid(db_.get());
    transaction.commit();
    return started;
  }

  void report(std::int64_t trial_id, std::int64_t step, double value) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    require_running(trial_id, "report on");
    Statement insert(db_,
                     "INSERT INTO intermediate_values(trial_id, step, value) VALUES(?1, ?2, ?3) "
                     "ON CONFLICT(trial_id, step) DO NOTHING");
    insert.bind_int(1, trial_id).bind_int(2, step).bind_double(3, value).run();
    Statement beat(db_, "UPDATE trials SET heartbeat = ?2 WHERE trial_id = ?1");
    beat.bind_int(1, trial_id).bind_double(2, now_seconds()).run();
    transaction.commit();
  }

  void set_run_dir(std::int64_t trial_id, const std::string& run_dir) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    Statement update(db_, "UPDATE trials SET run_dir = ?2 WHERE trial_id = ?1");
    update.bind_int(1, trial_id).bind_text(2, run_dir).run();
    if (sqlite3_changes(db_.get()) == 0) throw unknown_trial(trial_id);
    transaction.commit();
  }

  void heartbeat(std::int64_t trial_id) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    require_running(trial_id, "heartbeat");
    Statement update(db_, "UPDATE trials SET heartbeat = ?2 WHERE trial_id = ?1");
    update.bind_int(1, trial_id).bind_double(2, now_seconds()).run();
    transaction.commit();
  }

  void finish(std::int64_t trial_id, TrialState state, std::optional<double> value) override {
    if (state == TrialState::kRunning) {
      throw std::invalid_argument(
          fmt::format("trial id {}: finish needs COMPLETE, PRUNED or FAIL, not RUNNING", trial_id));
    }
    if (state == TrialState::kComplete && !value) {
      throw std::invalid_argument(
          fmt::format("trial id {}: a COMPLETE trial needs a value", trial_id));
    }
    if (state == TrialState::kFail && value) {
      throw std::invalid_argument(
          fmt::format("trial id {}: a FAIL trial has no value, got {}", trial_id, *value));
    }
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    require_running(trial_id, "finish");
    if (state == TrialState::kPruned && !value) {
      Statement last(db_,
                     "SELECT value FROM intermediate_values WHERE trial_id = ?1 "
                     "ORDER BY step DESC LIMIT 1");
      if (last.bind_int(1, trial_id).step()) value = last.double_or_nan_at(0);
    }
    Statement update(db_,
                     "UPDATE trials SET state = ?2, value = ?3, finished = ?4 WHERE trial_id = ?1");
    update.bind_int(1, trial_id)
        .bind_text(2, to_string(state))
        .bind_optional(3, value)
        .bind_double(4, now_seconds())
        .run();
    transaction.commit();
  }

  std::vector<int> fail_stale_trials(int study, double stale_after_seconds) override {
    if (!(stale_after_seconds >= 0)) {
      throw std::invalid_argument(
          fmt::format("stale_after_seconds must be >= 0, got {}", stale_after_seconds));
    }
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kWrite);
    require_study(study);
    const double now = now_seconds();
    Statement stale(db_,
                    "SELECT trial_id, number, params, retry_of FROM trials WHERE study_id = ?1 "
                    "AND state = 'RUNNING' AND heartbeat < ?2 ORDER BY number");
    stale.bind_int(1, study).bind_double(2, now - stale_after_seconds);
    struct Stale {
      std::int64_t id;
      int number;
      std::string params;
      bool is_retry;
    };
    std::vector<Stale> found;  // read them all before writing to the table being read
    while (stale.step()) {
      found.push_back({stale.int_at(0), static_cast<int>(stale.int_at(1)), stale.text_at(2),
                       !stale.is_null(3)});
    }
    std::vector<int> failed;
    for (const auto& trial : found) {
      Statement fail(db_, "UPDATE trials SET state = 'FAIL', finished = ?2 WHERE trial_id = ?1");
      fail.bind_int(1, trial.id).bind_double(2, now).run();
      if (!trial.is_retry) {  // queue its parameters, once
        Statement queue(db_,
                        "INSERT INTO retry_queue(study_id, failed_number, params) "
                        "VALUES(?1, ?2, ?3) ON CONFLICT(study_id, failed_number) DO NOTHING");
        queue.bind_int(1, study).bind_int(2, trial.number).bind_text(3, trial.params).run();
      }
      failed.push_back(trial.number);
    }
    transaction.commit();
    return failed;
  }

  std::vector<StoredTrial> trials(int study) const override {
    std::lock_guard lock(mutex_);
    Transaction transaction(db_, Transaction::Kind::kRead);
    require_study(study);
    auto stored = load_trials(study);
    transaction.commit();
    return stored;
  }

 private:
  /// Switches the file to WAL (it stays so). On a new file several workers may
  /// try at once; SQLite then answers SQLITE_BUSY at once instead of waiting
  /// (waiting could deadlock), so this retries until the busy timeout.
  void use_wal_journal() {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(kSqliteBusyTimeoutSeconds);
    for (;;) {
      std::string mode;
      const auto read_mode = [](void* out, int /*columns*/, char** values, char** /*names*/) {
        *static_cast<std::string*>(out) = values[0] ? values[0] : "";
        return 0;
      };
      const int rc = sqlite3_exec(db_.get(), "PRAGMA journal_mode=WAL", read_mode, &mode, nullptr);
      if (rc == SQLITE_OK) {
        if (mode == "wal") return;
        throw std::runtime_error(fmt::format(
            "SQLite storage {}: cannot use a WAL journal (journal_mode is '{}'); is the file "
            "on a network file system?",
            db_.path(), mode));
      }
      const int primary = rc & 0xff;
      if ((primary != SQLITE_BUSY && primary != SQLITE_LOCKED) ||
          std::chrono::steady_clock::now() > deadline) {
        db_.fail("PRAGMA journal_mode=WAL");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  void create_or_check_schema() {
    Transaction transaction(db_, Transaction::Kind::kWrite);
    Statement version_query(db_, "PRAGMA user_version");
    version_query.step();
    const auto version = version_query.int_at(0);
    if (version > kSchemaVersion) {
      throw std::runtime_error(fmt::format(
          "SQLite storage {}: schema version {} is newer than this build's {}; update rl",
          db_.path(), version, kSchemaVersion));
    }
    if (version == 0) {
      Statement tables(db_, "SELECT COUNT(*) FROM sqlite_master");
      tables.step();
      if (tables.int_at(0) > 0) {
        throw std::runtime_error(fmt::format(
            "SQLite storage {}: the database has tables but no schema version: it is not a "
            "study storage (an Optuna database, say)",
            db_.path()));
      }
      db_.exec(kSchema, "cannot create the schema");
      db_.exec(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
    }
    transaction.commit();
  }

  nlohmann::json parse_json(const std::string& text, const std::string& what) const {
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {
      throw std::runtime_error(
          fmt::format("SQLite storage {}: {} is not JSON: {}", db_.path(), what, error.what()));
    }
  }

  Params parse_params(const std::string& text, int number) const {
    const auto json = parse_json(text, fmt::format("the params of trial {}", number));
    if (!json.is_object()) {
      throw std::runtime_error(fmt::format(
          "SQLite storage {}: the params of trial {} are not a JSON object", db_.path(), number));
    }
    return json.get<Params>();
  }

  void require_study(int study) const {
    Statement find(db_, "SELECT 1 FROM studies WHERE study_id = ?1");
    if (!find.bind_int(1, study).step()) {
      throw std::invalid_argument(fmt::format("no study with id {} in {}", study, db_.path()));
    }
  }

  std::invalid_argument unknown_trial(std::int64_t trial_id) const {
    return std::invalid_argument(fmt::format("no trial with id {} in {}", trial_id, db_.path()));
  }

  /// Throws unless the trial exists and is RUNNING; `action` names the call.
  void require_running(std::int64_t trial_id, const char* action) const {
    Statement find(db_, "SELECT number, state FROM trials WHERE trial_id = ?1");
    if (!find.bind_int(1, trial_id).step()) throw unknown_trial(trial_id);
    const std::string state = find.text_at(1);
    if (state != "RUNNING") {
      throw TrialNotRunning(fmt::format(
          "cannot {} trial {} (id {}) in {}: it is {}, not RUNNING (failed as stale by another "
          "worker?)",
          action, find.int_at(0), trial_id, db_.path(), state));
    }
  }

  /// Every trial of `study` with its intermediate values, inside the caller's
  /// transaction.
  std::vector<StoredTrial> load_trials(int study) const {
    Statement rows(db_,
                   "SELECT trial_id, number, state, params, value, worker, run_dir, started, "
                   "finished, heartbeat, retry_of FROM trials WHERE study_id = ?1 ORDER BY number");
    rows.bind_int(1, study);
    std::vector<StoredTrial> stored;
    std::map<std::int64_t, std::size_t> index_of_id;
    while (rows.step()) {
      StoredTrial trial;
      trial.id = rows.int_at(0);
      trial.trial.number = static_cast<int>(rows.int_at(1));
      try {
        trial.trial.state = trial_state_from_string(rows.text_at(2));
      } catch (const std::invalid_argument& error) {
        throw std::runtime_error(fmt::format("SQLite storage {}: trial {}: {}", db_.path(),
                                             trial.trial.number, error.what()));
      }
      trial.trial.params = parse_params(rows.text_at(3), trial.trial.number);
      if (!rows.is_null(4)) {
        trial.trial.value = rows.double_at(4);
      } else if (trial.trial.state == TrialState::kComplete) {
        trial.trial.value = kNan;  // finish() refuses COMPLETE without a value: it was NaN
      }
      trial.worker = rows.text_at(5);
      trial.run_dir = rows.text_at(6);
      trial.started = rows.double_at(7);
      trial.finished = rows.is_null(8) ? 0.0 : rows.double_at(8);
      trial.heartbeat = rows.double_at(9);
      if (!rows.is_null(10)) trial.retry_of = static_cast<int>(rows.int_at(10));
      index_of_id[trial.id] = stored.size();
      stored.push_back(std::move(trial));
    }
    Statement values(db_,
                     "SELECT iv.trial_id, iv.step, iv.value FROM intermediate_values AS iv "
                     "JOIN trials AS t ON t.trial_id = iv.trial_id WHERE t.study_id = ?1");
    values.bind_int(1, study);
    while (values.step()) {
      auto& trial = stored.at(index_of_id.at(values.int_at(0))).trial;
      trial.intermediate_values[values.int_at(1)] = values.double_or_nan_at(2);
    }
    return stored;
  }

  Database db_;
  /// Serialises calls from the threads of one process: a transaction is per
  /// connection, so two calls must not interleave on it.
  mutable std::mutex mutex_;
};

/// `url` with any user:password@ replaced, for error messages.
std::string redacted(const std::string& url) {
  const auto scheme_end = url.find("://");
  if (scheme_end == std::string::npos) return url;
  const auto authority = scheme_end + 3;
  const auto at = url.find('@', authority);
  const auto slash = url.find('/', authority);
  if (at == std::string::npos || (slash != std::string::npos && slash < at)) return url;
  return url.substr(0, authority) + "***" + url.substr(at);
}

/// The scheme of "scheme://...", lower-cased, if `text` starts with one.
std::optional<std::string> url_scheme(const std::string& text) {
  const auto end = text.find("://");
  if (end == std::string::npos || end == 0) return std::nullopt;
  std::string scheme = text.substr(0, end);
  const bool valid =
      std::isalpha(static_cast<unsigned char>(scheme[0])) &&
      std::all_of(scheme.begin(), scheme.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
      });
  if (!valid) return std::nullopt;
  std::transform(scheme.begin(), scheme.end(), scheme.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  return scheme;
}

constexpr const char* kSqliteForms =
    "sqlite:///relative/path.db, sqlite:////absolute/path.db or a file path";

}  // namespace

std::unique_ptr<StudyStorage> open_sqlite_storage(const std::string& path) {
  return std::make_unique<SqliteStorage>(path);
}

std::unique_ptr<StudyStorage> open_storage(const std::string& url) {
  if (url.empty()) {
    throw std::invalid_argument(fmt::format("the storage URL is empty; use {}", kSqliteForms));
  }
  const auto scheme = url_scheme(url);
  if (!scheme) {
    if (url.rfind("sqlite:", 0) == 0) {
      throw std::invalid_argument(
          fmt::format("storage URL '{}' is not a SQLite URL; use {}", url, kSqliteForms));
    }
    return open_sqlite_storage(url);  // a plain file path
  }
  if (*scheme == "postgresql" || *scheme == "postgres" || scheme->rfind("postgresql+", 0) == 0) {
    throw std::invalid_argument(
        fmt::format("storage URL '{}': PostgreSQL storage is not built yet; on one machine use {}",
                    redacted(url), kSqliteForms));
  }
  if (*scheme != "sqlite") {
    throw std::invalid_argument(fmt::format("storage URL '{}' has an unknown scheme '{}'; use {}",
                                            redacted(url), *scheme, kSqliteForms));
  }
  const std::string rest = url.substr(scheme->size() + 3);  // after "sqlite://"
  if (rest.empty()) {
    throw std::invalid_argument(fmt::format(
        "storage URL '{}' names an in-memory database, which workers cannot share; use {}", url,
        kSqliteForms));
  }
  if (rest.front() != '/') {
    throw std::invalid_argument(
        fmt::format("storage URL '{}' names a host ('{}'); SQLite URLs have none: use {}",
                    redacted(url), rest.substr(0, rest.find('/')), kSqliteForms));
  }
  const std::string path =
      rest.substr(1);  // "sqlite:///a.db" -> "a.db", "sqlite:////a.db" -> "/a.db"
  if (path.empty()) {
    throw std::invalid_argument(
        fmt::format("storage URL '{}' has no file path; use {}", url, kSqliteForms));
  }
  if (path == ":memory:") {
    throw std::invalid_argument(fmt::format(
        "storage URL '{}' names an in-memory database, which workers cannot share; use {}", url,
        kSqliteForms));
  }
  if (path.find('?') != std::string::npos) {
    throw std::invalid_argument(
        fmt::format("storage URL '{}' has a query ('?...'), which is not supported; use {}", url,
                    kSqliteForms));
  }
  return open_sqlite_storage(path);
}

}  // namespace rl::study
