#pragma once
// What the study storage needs of a SQL database, so that one implementation
// of its rules (sql_storage.cpp) runs on SQLite and on PostgreSQL alike.
// Statements are written once, with numbered placeholders ?1, ?2, ... (each
// connection turns them into its own) and SQL that both dialects read the same;
// the few places where they differ (column types, the schema version, how a
// writer takes the lock) are the connection's.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "rl/study/storage.hpp"

namespace rl::study {

/// `url` with any password (user:password@, or password=... in the query)
/// replaced by ***, for messages.
std::string redacted_url(const std::string& url);

namespace sql {

/// A value bound to a statement or read from a row: NULL, an integer, a double
/// or text.
using Value = std::variant<std::monostate, std::int64_t, double, std::string>;

/// One row of a result. Columns convert as asked: PostgreSQL sends text, SQLite
/// typed values, and either reads back as the column's type.
class Row {
 public:
  Row(std::vector<Value> columns, const std::string* where)
      : columns_(std::move(columns)), where_(where) {}

  bool is_null(int column) const;
  std::int64_t int_at(int column) const;
  /// A number; NULL reads as NaN (SQLite and this storage keep NaN as NULL).
  double double_at(int column) const;
  std::string text_at(int column) const;

 private:
  const Value& at(int column) const;

  std::vector<Value> columns_;
  const std::string* where_;  ///< the connection's description, for errors
};

enum class TransactionKind {
  kRead,   ///< one consistent snapshot for several reads
  kWrite,  ///< the storage's one write lock, taken before anything is read
};

/// A connection to one database. Not thread-safe: the storage serialises calls.
class Connection {
 public:
  virtual ~Connection() = default;

  /// "SQLite storage runs/study.db", "PostgreSQL storage host:5432/db": the
  /// start of every error message.
  virtual const std::string& where() const = 0;

  /// Runs one statement (placeholders ?1, ?2, ...) and returns its rows.
  /// Throws std::runtime_error "<where>: <what went wrong>".
  virtual std::vector<Row> query(const std::string& sql, const std::vector<Value>& values = {}) = 0;
  /// Runs several statements that bind no values (the schema).
  virtual void execute_script(const std::string& sql) = 0;

  virtual void begin(TransactionKind kind) = 0;
  virtual void commit() = 0;
  /// Never throws: it runs while an exception unwinds.
  virtual void rollback() noexcept = 0;

  /// The dialect's column types for the shared schema.
  virtual const char* id_column_type() const = 0;  ///< an auto-numbered primary key
  virtual const char* real_column_type() const = 0;

  /// The stored schema version, 0 if none; inside a write transaction.
  virtual int schema_version() = 0;
  virtual void set_schema_version(int version) = 0;
  /// Whether the database holds any table (to tell an empty database from
  /// someone else's).
  virtual bool has_tables() = 0;
};

/// BEGIN on construction, ROLLBACK on destruction unless commit() ran (so an
/// exception anywhere inside, the sampler's included, leaves nothing behind).
class Transaction {
 public:
  Transaction(Connection& connection, TransactionKind kind) : connection_(connection) {
    connection_.begin(kind);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() {
    if (open_) connection_.rollback();
  }

  void commit() {
    connection_.commit();
    open_ = false;
  }

 private:
  Connection& connection_;
  bool open_ = true;
};

/// The study storage on `connection`: creates the schema in an empty database,
/// checks the version of an existing one.
std::unique_ptr<StudyStorage> make_storage(std::unique_ptr<Connection> connection);

}  // namespace sql
}  // namespace rl::study
