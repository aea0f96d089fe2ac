// StudyStorage on a SQL database shared by workers: the rules, once, for
// SQLite and PostgreSQL. The schema follows Optuna's RDB storage in spirit
// (studies, trials, intermediate values, and a queue of parameters to retry)
// but is our own:
//
//   studies(study_id, name UNIQUE, direction, spec JSON, created)
//   trials(trial_id, study_id, number, state, params JSON, value, worker,
//          run_dir, started, finished, heartbeat, retry_of, paused, UNIQUE(study_id, number))
//   intermediate_values(trial_id, step, value, PRIMARY KEY(trial_id, step))
//   retry_queue(study_id, failed_number, params JSON, taken, UNIQUE(study_id, failed_number))
//
// Every state change is one write transaction, which takes the database's one
// write lock before it reads anything (SQLite's BEGIN IMMEDIATE, an advisory
// lock on PostgreSQL): trial numbers, the budget and the retry queue are
// decided by one writer at a time, while readers go on. Times are Unix seconds.
// NaN is stored as NULL in both databases, so both read back the same.
// Schema versions: 1, the first; 2 added trials.paused (a version-1 storage is
// upgraded in place when opened, its trials unpaused).

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include "rl/study/sql_connection_internal.hpp"

namespace rl::study::sql {

// ---- Row ----

const Value& Row::at(int column) const {
  if (column < 0 || static_cast<std::size_t>(column) >= columns_.size()) {
    throw std::logic_error(
        fmt::format("{}: no column {} in a row of {}", *where_, column, columns_.size()));
  }
  return columns_[static_cast<std::size_t>(column)];
}

bool Row::is_null(int column) const { return std::holds_alternative<std::monostate>(at(column)); }

std::int64_t Row::int_at(int column) const {
  const Value& value = at(column);
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return *integer;
  if (const auto* text = std::get_if<std::string>(&value)) {
    std::size_t used = 0;
    try {
      const auto parsed = std::stoll(*text, &used);
      if (used == text->size()) return parsed;
    } catch (const std::logic_error&) {
    }
    throw std::runtime_error(fmt::format("{}: '{}' is not an integer", *where_, *text));
  }
  throw std::runtime_error(fmt::format("{}: column {} is not an integer", *where_, column));
}

double Row::double_at(int column) const {
  const Value& value = at(column);
  if (std::holds_alternative<std::monostate>(value)) return std::nan("");
  if (const auto* real = std::get_if<double>(&value)) return *real;
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return static_cast<double>(*integer);
  const auto& text = std::get<std::string>(value);
  // strtod reads PostgreSQL's shortest exact digits back bit for bit, and its
  // "Infinity" and "NaN".
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw std::runtime_error(fmt::format("{}: '{}' is not a number", *where_, text));
  }
  return parsed;
}

std::string Row::text_at(int column) const {
  const Value& value = at(column);
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  if (std::holds_alternative<std::monostate>(value)) return {};
  throw std::runtime_error(fmt::format("{}: column {} is not text", *where_, column));
}

namespace {

constexpr int kSchemaVersion = 2;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

/// The schema, with the dialect's id and real column types put in.
std::string schema_sql(const Connection& connection) {
  return fmt::format(R"sql(
CREATE TABLE studies(
  study_id {id},
  name TEXT UNIQUE NOT NULL,
  direction TEXT NOT NULL CHECK(direction IN ('minimize', 'maximize')),
  spec TEXT NOT NULL,
  created {real} NOT NULL);
CREATE TABLE trials(
  trial_id {id},
  study_id BIGINT NOT NULL REFERENCES studies(study_id),
  number INTEGER NOT NULL,
  state TEXT NOT NULL CHECK(state IN ('RUNNING', 'COMPLETE', 'PRUNED', 'FAIL')),
  params TEXT NOT NULL,
  value {real},
  worker TEXT NOT NULL,
  run_dir TEXT NOT NULL DEFAULT '',
  started {real} NOT NULL,
  finished {real},
  heartbeat {real} NOT NULL,
  retry_of INTEGER,
  paused INTEGER NOT NULL DEFAULT 0,
  UNIQUE(study_id, number));
CREATE INDEX trials_by_state ON trials(study_id, state);
CREATE TABLE intermediate_values(
  trial_id BIGINT NOT NULL REFERENCES trials(trial_id),
  step BIGINT NOT NULL,
  value {real},
  PRIMARY KEY(trial_id, step));
CREATE TABLE retry_queue(
  study_id BIGINT NOT NULL REFERENCES studies(study_id),
  failed_number INTEGER NOT NULL,
  params TEXT NOT NULL,
  taken INTEGER NOT NULL DEFAULT 0,
  UNIQUE(study_id, failed_number));
)sql",
                     fmt::arg("id", connection.id_column_type()),
                     fmt::arg("real", connection.real_column_type()));
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string params_to_json(const Params& params) { return nlohmann::json(params).dump(); }

/// NaN is bound as NULL (SQLite would do so anyway; PostgreSQL is told to).
Value real(double value) { return std::isnan(value) ? Value{} : Value{value}; }
Value optional_real(std::optional<double> value) { return value ? real(*value) : Value{}; }
Value integer(std::int64_t value) { return Value{value}; }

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

class SqlStorage : public StudyStorage {
 public:
  explicit SqlStorage(std::unique_ptr<Connection> connection) : db_(std::move(connection)) {
    create_or_check_schema();
  }

  int open_study(const std::string& name, Direction direction,
                 const nlohmann::json& spec) override {
    if (name.empty()) throw std::invalid_argument("a study needs a name, got an empty one");
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    const auto found =
        db_->query("SELECT study_id, direction, spec FROM studies WHERE name = ?1", {name});
    if (!found.empty()) {
      const auto& row = found.front();
      const int id = static_cast<int>(row.int_at(0));
      const std::string stored_direction = row.text_at(1);
      if (stored_direction != to_string(direction)) {
        throw std::invalid_argument(fmt::format(
            "study '{}' in {} is to {}, not {}: a worker joining it needs the same direction", name,
            db_->where(), stored_direction, to_string(direction)));
      }
      const auto stored_spec = parse_json(row.text_at(2), "the spec of study '" + name + "'");
      if (stored_spec != spec) {
        throw std::invalid_argument(fmt::format(
            "study '{}' in {} was created with another spec; it differs at {}. A new spec "
            "needs a new study name",
            name, db_->where(), spec_differences(stored_spec, spec)));
      }
      transaction.commit();
      return id;
    }
    const auto inserted = db_->query(
        "INSERT INTO studies(name, direction, spec, created) VALUES(?1, ?2, ?3, ?4) "
        "RETURNING study_id",
        {name, to_string(direction), spec.dump(), real(now_seconds())});
    const auto id = inserted.at(0).int_at(0);
    transaction.commit();
    return static_cast<int>(id);
  }

  std::optional<StoredTrial> start_trial(
      int study, const std::string& worker, int budget,
      const std::function<Params(const std::vector<Trial>& history)>& sample) override {
    if (budget < 0) throw std::invalid_argument(fmt::format("budget {} is negative", budget));
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    require_study(study);

    const auto paused = db_->query(
        "SELECT trial_id FROM trials WHERE study_id = ?1 AND state = 'RUNNING' AND paused = 1 "
        "ORDER BY number LIMIT 1",
        {integer(study)});
    if (!paused.empty()) {
      const std::int64_t id = paused.front().int_at(0);
      db_->query("UPDATE trials SET paused = 0, worker = ?2, heartbeat = ?3 WHERE trial_id = ?1",
                 {integer(id), worker, real(now_seconds())});
      for (auto& stored : load_trials(study)) {
        if (stored.id != id) continue;
        transaction.commit();
        stored.resumed = true;
        return std::move(stored);
      }
    }

    const auto counted = db_->query(
        "SELECT COUNT(*) FROM trials WHERE study_id = ?1 "
        "AND state IN ('COMPLETE', 'PRUNED', 'RUNNING')",
        {integer(study)});
    if (counted.at(0).int_at(0) >= budget) return std::nullopt;  // rolls back: nothing written

    const auto next = db_->query(
        "SELECT COALESCE(MAX(number) + 1, 0) FROM trials WHERE study_id = ?1", {integer(study)});

    StoredTrial started;
    started.trial.number = static_cast<int>(next.at(0).int_at(0));
    started.worker = worker;

    const auto retry = db_->query(
        "SELECT failed_number, params FROM retry_queue "
        "WHERE study_id = ?1 AND taken = 0 ORDER BY failed_number LIMIT 1",
        {integer(study)});
    if (!retry.empty()) {
      started.retry_of = static_cast<int>(retry.front().int_at(0));
      started.trial.params = parse_params(retry.front().text_at(1), *started.retry_of);
      db_->query("UPDATE retry_queue SET taken = 1 WHERE study_id = ?1 AND failed_number = ?2",
                 {integer(study), integer(*started.retry_of)});
    } else {
      std::vector<Trial> history;
      for (auto& stored : load_trials(study)) history.push_back(std::move(stored.trial));
      started.trial.params = sample(history);  // under the write lock: nobody else samples now
    }

    started.started = started.heartbeat = now_seconds();
    const auto inserted = db_->query(
        "INSERT INTO trials(study_id, number, state, params, worker, started, heartbeat, "
        "retry_of) VALUES(?1, ?2, 'RUNNING', ?3, ?4, ?5, ?5, ?6) RETURNING trial_id",
        {integer(study), integer(started.trial.number), params_to_json(started.trial.params),
         worker, real(started.started), started.retry_of ? integer(*started.retry_of) : Value{}});
    started.id = inserted.at(0).int_at(0);
    transaction.commit();
    return started;
  }

  void report(std::int64_t trial_id, std::int64_t step, double value) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    require_running(trial_id, "report on");
    db_->query(
        "INSERT INTO intermediate_values(trial_id, step, value) VALUES(?1, ?2, ?3) "
        "ON CONFLICT(trial_id, step) DO NOTHING",
        {integer(trial_id), integer(step), real(value)});
    db_->query("UPDATE trials SET heartbeat = ?2 WHERE trial_id = ?1",
               {integer(trial_id), real(now_seconds())});
    transaction.commit();
  }

  void set_run_dir(std::int64_t trial_id, const std::string& run_dir) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    const auto updated =
        db_->query("UPDATE trials SET run_dir = ?2 WHERE trial_id = ?1 RETURNING trial_id",
                   {integer(trial_id), run_dir});
    if (updated.empty()) throw unknown_trial(trial_id);
    transaction.commit();
  }

  void heartbeat(std::int64_t trial_id) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    require_running(trial_id, "heartbeat");
    db_->query("UPDATE trials SET heartbeat = ?2 WHERE trial_id = ?1",
               {integer(trial_id), real(now_seconds())});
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
    Transaction transaction(*db_, TransactionKind::kWrite);
    require_running(trial_id, "finish");
    if (state == TrialState::kPruned && !value) {
      const auto last = db_->query(
          "SELECT value FROM intermediate_values WHERE trial_id = ?1 ORDER BY step DESC LIMIT 1",
          {integer(trial_id)});
      if (!last.empty()) value = last.front().double_at(0);
    }
    db_->query("UPDATE trials SET state = ?2, value = ?3, finished = ?4 WHERE trial_id = ?1",
               {integer(trial_id), to_string(state), optional_real(value), real(now_seconds())});
    transaction.commit();
  }

  void pause(std::int64_t trial_id) override {
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    require_running(trial_id, "pause");
    db_->query("UPDATE trials SET paused = 1 WHERE trial_id = ?1", {integer(trial_id)});
    transaction.commit();
  }

  std::vector<int> fail_stale_trials(int study, double stale_after_seconds) override {
    if (!(stale_after_seconds >= 0)) {
      throw std::invalid_argument(
          fmt::format("stale_after_seconds must be >= 0, got {}", stale_after_seconds));
    }
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kWrite);
    require_study(study);
    const double now = now_seconds();
    const auto stale = db_->query(
        "SELECT trial_id, number, params, retry_of FROM trials WHERE study_id = ?1 "
        "AND state = 'RUNNING' AND paused = 0 AND heartbeat < ?2 ORDER BY number",
        {integer(study), real(now - stale_after_seconds)});
    std::vector<int> failed;
    for (const auto& row : stale) {
      db_->query("UPDATE trials SET state = 'FAIL', finished = ?2 WHERE trial_id = ?1",
                 {integer(row.int_at(0)), real(now)});
      if (row.is_null(3)) {  // not itself a retry: queue its parameters, once
        db_->query(
            "INSERT INTO retry_queue(study_id, failed_number, params) VALUES(?1, ?2, ?3) "
            "ON CONFLICT(study_id, failed_number) DO NOTHING",
            {integer(study), integer(row.int_at(1)), row.text_at(2)});
      }
      failed.push_back(static_cast<int>(row.int_at(1)));
    }
    transaction.commit();
    return failed;
  }

  std::vector<StoredTrial> trials(int study) const override {
    std::lock_guard lock(mutex_);
    Transaction transaction(*db_, TransactionKind::kRead);
    require_study(study);
    auto stored = load_trials(study);
    transaction.commit();
    return stored;
  }

 private:
  void create_or_check_schema() {
    Transaction transaction(*db_, TransactionKind::kWrite);
    const int version = db_->schema_version();
    if (version > kSchemaVersion) {
      throw std::runtime_error(
          fmt::format("{}: schema version {} is newer than this build's {}; update rl",
                      db_->where(), version, kSchemaVersion));
    }
    if (version == 0) {
      if (db_->has_tables()) {
        throw std::runtime_error(fmt::format(
            "{}: the database has tables but no schema version: it is not a study storage (an "
            "Optuna database, say)",
            db_->where()));
      }
      db_->execute_script(schema_sql(*db_));
      db_->set_schema_version(kSchemaVersion);
    } else if (version == 1) {
      db_->execute_script("ALTER TABLE trials ADD COLUMN paused INTEGER NOT NULL DEFAULT 0;");
      db_->set_schema_version(kSchemaVersion);
    }
    transaction.commit();
  }

  nlohmann::json parse_json(const std::string& text, const std::string& what) const {
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {
      throw std::runtime_error(
          fmt::format("{}: {} is not JSON: {}", db_->where(), what, error.what()));
    }
  }

  Params parse_params(const std::string& text, int number) const {
    const auto json = parse_json(text, fmt::format("the params of trial {}", number));
    if (!json.is_object()) {
      throw std::runtime_error(
          fmt::format("{}: the params of trial {} are not a JSON object", db_->where(), number));
    }
    return json.get<Params>();
  }

  void require_study(int study) const {
    if (db_->query("SELECT 1 FROM studies WHERE study_id = ?1", {integer(study)}).empty()) {
      throw std::invalid_argument(fmt::format("no study with id {} in {}", study, db_->where()));
    }
  }

  std::invalid_argument unknown_trial(std::int64_t trial_id) const {
    return std::invalid_argument(fmt::format("no trial with id {} in {}", trial_id, db_->where()));
  }

  /// Throws unless the trial exists and is RUNNING; `action` names the call.
  void require_running(std::int64_t trial_id, const char* action) const {
    const auto found = db_->query("SELECT number, state, paused FROM trials WHERE trial_id = ?1",
                                  {integer(trial_id)});
    if (found.empty()) throw unknown_trial(trial_id);
    const std::string state = found.front().text_at(1);
    if (state != "RUNNING") {
      throw TrialNotRunning(fmt::format(
          "cannot {} trial {} (id {}) in {}: it is {}, not RUNNING (failed as stale by another "
          "worker?)",
          action, found.front().int_at(0), trial_id, db_->where(), state));
    }
    if (found.front().int_at(2) != 0) {
      throw TrialNotRunning(
          fmt::format("cannot {} trial {} (id {}) in {}: it is paused, waiting to be resumed",
                      action, found.front().int_at(0), trial_id, db_->where()));
    }
  }

  /// Every trial of `study` with its intermediate values, inside the caller's
  /// transaction.
  std::vector<StoredTrial> load_trials(int study) const {
    const auto rows = db_->query(
        "SELECT trial_id, number, state, params, value, worker, run_dir, started, finished, "
        "heartbeat, retry_of, paused FROM trials WHERE study_id = ?1 ORDER BY number",
        {integer(study)});
    std::vector<StoredTrial> stored;
    std::map<std::int64_t, std::size_t> index_of_id;
    for (const auto& row : rows) {
      StoredTrial trial;
      trial.id = row.int_at(0);
      trial.trial.number = static_cast<int>(row.int_at(1));
      try {
        trial.trial.state = trial_state_from_string(row.text_at(2));
      } catch (const std::invalid_argument& error) {
        throw std::runtime_error(
            fmt::format("{}: trial {}: {}", db_->where(), trial.trial.number, error.what()));
      }
      trial.trial.params = parse_params(row.text_at(3), trial.trial.number);
      if (!row.is_null(4)) {
        trial.trial.value = row.double_at(4);
      } else if (trial.trial.state == TrialState::kComplete) {
        trial.trial.value = kNan;  // finish() refuses COMPLETE without a value: it was NaN
      }
      trial.worker = row.text_at(5);
      trial.run_dir = row.text_at(6);
      trial.started = row.double_at(7);
      trial.finished = row.is_null(8) ? 0.0 : row.double_at(8);
      trial.heartbeat = row.double_at(9);
      if (!row.is_null(10)) trial.retry_of = static_cast<int>(row.int_at(10));
      trial.paused = row.int_at(11) != 0;
      index_of_id[trial.id] = stored.size();
      stored.push_back(std::move(trial));
    }
    const auto values = db_->query(
        "SELECT iv.trial_id, iv.step, iv.value FROM intermediate_values AS iv "
        "JOIN trials AS t ON t.trial_id = iv.trial_id WHERE t.study_id = ?1",
        {integer(study)});
    for (const auto& row : values) {
      auto& trial = stored.at(index_of_id.at(row.int_at(0))).trial;
      trial.intermediate_values[row.int_at(1)] = row.double_at(2);
    }
    return stored;
  }

  std::unique_ptr<Connection> db_;
  /// Serialises calls from the threads of one process: a transaction is per
  /// connection, so two calls must not interleave on it.
  mutable std::mutex mutex_;
};

}  // namespace

std::unique_ptr<StudyStorage> make_storage(std::unique_ptr<Connection> connection) {
  return std::make_unique<SqlStorage>(std::move(connection));
}

}  // namespace rl::study::sql
