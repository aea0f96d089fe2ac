// The study storage on one SQLite file shared by the worker processes of a
// machine: WAL journal (readers go on while one writer writes), a busy timeout,
// PRAGMA user_version as the schema version, and BEGIN IMMEDIATE for writes, so
// a write transaction takes SQLite's one write lock before it reads anything
// and never reads, then finds it cannot write. A double bound to a REAL column
// reads back bit for bit except -0.0, which SQLite stores as the integer 0 (a
// REAL column keeps integral values as integers).

#include <fmt/format.h>
#include <sqlite3.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "rl/study/sql_connection_internal.hpp"
#include "rl/study/storage.hpp"

namespace rl::study {
namespace {

struct DatabaseCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};

class SqliteConnection : public sql::Connection {
 public:
  explicit SqliteConnection(const std::string& path) : where_("SQLite storage " + path) {
    sqlite3* db = nullptr;
    const int rc =
        sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    db_.reset(db);  // closed even when opening failed
    if (rc != SQLITE_OK) {
      throw std::runtime_error(
          fmt::format("{}: cannot open: {}", where_, db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
    }
    sqlite3_extended_result_codes(db, 1);
    sqlite3_busy_timeout(db, static_cast<int>(kSqliteBusyTimeoutSeconds * 1000));
    use_wal_journal();
    execute_script("PRAGMA foreign_keys=ON");
  }

  const std::string& where() const override { return where_; }

  std::vector<sql::Row> query(const std::string& sql,
                              const std::vector<sql::Value>& values) override {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql.c_str(), static_cast<int>(sql.size()), &raw, nullptr) !=
        SQLITE_OK) {
      fail("cannot prepare " + sql);
    }
    const std::unique_ptr<sqlite3_stmt, StatementFinalizer> statement(raw);
    for (std::size_t i = 0; i < values.size(); ++i) bind(statement.get(), i + 1, values[i], sql);
    std::vector<sql::Row> rows;
    for (;;) {
      const int rc = sqlite3_step(statement.get());
      if (rc == SQLITE_DONE) return rows;
      if (rc != SQLITE_ROW) fail(sql);
      rows.push_back(read_row(statement.get()));
    }
  }

  void execute_script(const std::string& sql) override {
    if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
      fail(sql.size() > 80 ? sql.substr(0, 80) + "..." : sql);
    }
  }

  void begin(sql::TransactionKind kind) override {
    execute_script(kind == sql::TransactionKind::kWrite ? "BEGIN IMMEDIATE" : "BEGIN");
  }
  void commit() override { execute_script("COMMIT"); }
  void rollback() noexcept override {
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
  }

  const char* id_column_type() const override { return "INTEGER PRIMARY KEY"; }
  const char* real_column_type() const override { return "REAL"; }

  int schema_version() override {
    return static_cast<int>(query("PRAGMA user_version", {}).at(0).int_at(0));
  }
  void set_schema_version(int version) override {
    execute_script("PRAGMA user_version = " + std::to_string(version));
  }
  bool has_tables() override {
    return query("SELECT COUNT(*) FROM sqlite_master", {}).at(0).int_at(0) > 0;
  }

 private:
  /// Throws std::runtime_error: "SQLite storage <file>: <what>: <SQLite's message>".
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: {}: {}", where_, what, sqlite3_errmsg(db_.get())));
  }

  void bind(sqlite3_stmt* statement, std::size_t position, const sql::Value& value,
            const std::string& sql) const {
    const int index = static_cast<int>(position);
    int rc = SQLITE_OK;
    if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      rc = sqlite3_bind_int64(statement, index, *integer);
    } else if (const auto* real = std::get_if<double>(&value)) {
      rc = sqlite3_bind_double(statement, index, *real);
    } else if (const auto* text = std::get_if<std::string>(&value)) {
      rc = sqlite3_bind_text(statement, index, text->data(), static_cast<int>(text->size()),
                             SQLITE_TRANSIENT);
    } else {
      rc = sqlite3_bind_null(statement, index);
    }
    if (rc != SQLITE_OK) fail("cannot bind a value in " + sql);
  }

  sql::Row read_row(sqlite3_stmt* statement) const {
    const int count = sqlite3_column_count(statement);
    std::vector<sql::Value> columns;
    columns.reserve(static_cast<std::size_t>(count));
    for (int c = 0; c < count; ++c) {
      switch (sqlite3_column_type(statement, c)) {
        case SQLITE_NULL:
          columns.emplace_back();
          break;
        case SQLITE_INTEGER:
          columns.emplace_back(static_cast<std::int64_t>(sqlite3_column_int64(statement, c)));
          break;
        case SQLITE_FLOAT:
          columns.emplace_back(sqlite3_column_double(statement, c));
          break;
        default: {
          const auto* text = sqlite3_column_text(statement, c);
          const int size = sqlite3_column_bytes(statement, c);
          columns.emplace_back(text ? std::string(reinterpret_cast<const char*>(text),
                                                  static_cast<std::size_t>(size))
                                    : std::string());
        }
      }
    }
    return sql::Row(std::move(columns), &where_);
  }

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
            "{}: cannot use a WAL journal (journal_mode is '{}'); is the file on a network file "
            "system?",
            where_, mode));
      }
      const int primary = rc & 0xff;
      if ((primary != SQLITE_BUSY && primary != SQLITE_LOCKED) ||
          std::chrono::steady_clock::now() > deadline) {
        fail("PRAGMA journal_mode=WAL");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  std::string where_;
  std::unique_ptr<sqlite3, DatabaseCloser> db_;
};

}  // namespace

std::unique_ptr<StudyStorage> open_sqlite_storage(const std::string& path) {
  return sql::make_storage(std::make_unique<SqliteConnection>(path));
}

}  // namespace rl::study
