// The study storage on a PostgreSQL database (libpqxx), for workers on several
// machines. The schema is the SQLite one with PostgreSQL's types (identity
// keys, DOUBLE PRECISION) and a table rl_schema holding its version. A write
// transaction first takes a transaction-scoped advisory lock (one key for the
// whole database), so writers decide trial numbers, the budget and the retry
// queue one at a time, as SQLite's single write lock makes them; reads run in a
// REPEATABLE READ snapshot and never wait. Doubles travel as text with the
// shortest digits that read back exactly, so values round-trip bit for bit
// (-0.0 included); NaN is stored as NULL, as with SQLite.

#include <fmt/format.h>

#include <cmath>
#include <pqxx/pqxx>
#include <stdexcept>

#include "rl/study/sql_connection_internal.hpp"
#include "rl/study/storage.hpp"

namespace rl::study {
namespace {

/// The advisory lock every writer takes: "rl_study" in ASCII.
constexpr long long kWriteLockKey = 0x726c5f7374756479LL;

/// "?12" -> "$12": the shared statements' placeholders in PostgreSQL's spelling
/// (no statement here has a '?' inside a string literal).
std::string dollar_placeholders(const std::string& sql) {
  std::string converted = sql;
  for (std::size_t i = 0; i + 1 < converted.size(); ++i) {
    if (converted[i] == '?' && std::isdigit(static_cast<unsigned char>(converted[i + 1]))) {
      converted[i] = '$';
    }
  }
  return converted;
}

std::string as_text(double value) {
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  return fmt::format("{}", value);  // the shortest digits that read back exactly
}

class PostgresConnection : public sql::Connection {
 public:
  PostgresConnection(const std::string& url, const std::string& shown_url)
      : url_(url), where_("PostgreSQL storage " + shown_url) {
    connect();
  }

  const std::string& where() const override { return where_; }

  std::vector<sql::Row> query(const std::string& sql,
                              const std::vector<sql::Value>& values) override {
    std::vector<std::string> texts(values.size());
    std::vector<const char*> parameters(values.size(), nullptr);  // nullptr is NULL
    for (std::size_t i = 0; i < values.size(); ++i) {
      const auto& value = values[i];
      if (std::holds_alternative<std::monostate>(value)) continue;
      if (const auto* integer = std::get_if<std::int64_t>(&value)) {
        texts[i] = std::to_string(*integer);
      } else if (const auto* real = std::get_if<double>(&value)) {
        texts[i] = as_text(*real);
      } else {
        texts[i] = std::get<std::string>(value);
      }
      parameters[i] = texts[i].c_str();
    }
    pqxx::result result;
    guarded(sql, [&] {
      result = transaction().exec_params(dollar_placeholders(sql),
                                         pqxx::prepare::make_dynamic_params(parameters));
    });
    std::vector<sql::Row> rows;
    rows.reserve(result.size());
    for (const auto& row : result) {
      std::vector<sql::Value> columns;
      columns.reserve(row.size());
      for (const auto& field : row) {
        if (field.is_null()) {
          columns.emplace_back();
        } else {
          columns.emplace_back(std::string(field.c_str(), field.size()));
        }
      }
      rows.emplace_back(std::move(columns), &where_);
    }
    return rows;
  }

  void execute_script(const std::string& sql) override {
    guarded(sql, [&] { transaction().exec(sql); });
  }

  void begin(sql::TransactionKind kind) override {
    if (transaction_) throw std::logic_error(where_ + ": a transaction is already open");
    // A connection lost between transactions (a server restart, a network
    // hiccup, an idle timeout) is opened again: nothing was in flight.
    if (!connection_->is_open()) connect();
    try {
      open_transaction(kind);
    } catch (const pqxx::broken_connection&) {
      connect();  // once: a server that stays away is reported
      guarded("BEGIN", [&] { open_transaction(kind); });
    } catch (...) {
      guarded("BEGIN", [] { throw; });  // the error, in the storage's words
    }
  }

 private:
  void open_transaction(sql::TransactionKind kind) {
    {
      std::unique_ptr<pqxx::dbtransaction> opened;
      if (kind == sql::TransactionKind::kWrite) {
        opened = std::make_unique<pqxx::work>(*connection_);
        opened->exec(fmt::format("SELECT pg_advisory_xact_lock({})", kWriteLockKey));
      } else {
        opened = std::make_unique<
            pqxx::transaction<pqxx::repeatable_read, pqxx::readwrite_policy::read_only>>(
            *connection_);
      }
      transaction_ = std::move(opened);  // only once it holds what it should
    }
  }

 public:
  void commit() override {
    guarded("COMMIT", [&] { transaction().commit(); });
    transaction_.reset();
  }

  void rollback() noexcept override {
    if (!transaction_) return;
    try {
      transaction_->abort();
    } catch (...) {  // a lost connection rolls back on the server by itself
    }
    transaction_.reset();
  }

  const char* id_column_type() const override {
    return "BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY";
  }
  const char* real_column_type() const override { return "DOUBLE PRECISION"; }

  int schema_version() override {
    const auto table = query("SELECT to_regclass('rl_schema') IS NOT NULL", {});
    if (table.at(0).text_at(0) != "t") return 0;
    const auto version = query("SELECT version FROM rl_schema", {});
    return version.empty() ? 0 : static_cast<int>(version.front().int_at(0));
  }
  void set_schema_version(int version) override {
    execute_script("CREATE TABLE IF NOT EXISTS rl_schema(version INTEGER NOT NULL)");
    query("DELETE FROM rl_schema", {});
    query("INSERT INTO rl_schema(version) VALUES(?1)", {static_cast<std::int64_t>(version)});
  }
  bool has_tables() override {
    return query(
               "SELECT COUNT(*) FROM information_schema.tables "
               "WHERE table_schema = current_schema()",
               {})
               .at(0)
               .int_at(0) > 0;
  }

 private:
  void connect() {
    try {
      connection_ = std::make_unique<pqxx::connection>(url_);
    } catch (const std::exception& error) {
      throw std::runtime_error(
          fmt::format("{}: cannot connect: {}", where_, trimmed(error.what())));
    }
  }

  static std::string trimmed(std::string text) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    return text;
  }

  pqxx::transaction_base& transaction() {
    if (!transaction_) throw std::logic_error(where_ + ": a statement outside a transaction");
    return *transaction_;
  }

  /// Runs `action`, turning libpqxx's errors into std::runtime_error naming the
  /// storage and the statement.
  template <class Action>
  void guarded(const std::string& sql, Action&& action) {
    try {
      action();
    } catch (const pqxx::broken_connection& error) {
      throw std::runtime_error(
          fmt::format("{}: the connection is lost: {}", where_, trimmed(error.what())));
    } catch (const pqxx::sql_error& error) {
      const std::string shown = sql.size() > 80 ? sql.substr(0, 80) + "..." : sql;
      throw std::runtime_error(
          fmt::format("{}: {}: {}", where_, trimmed(shown), trimmed(error.what())));
    } catch (const pqxx::failure& error) {
      throw std::runtime_error(fmt::format("{}: {}", where_, trimmed(error.what())));
    }
  }

  std::string url_;
  std::string where_;
  std::unique_ptr<pqxx::connection> connection_;
  std::unique_ptr<pqxx::dbtransaction> transaction_;
};

}  // namespace

std::unique_ptr<StudyStorage> open_postgres_storage(const std::string& url) {
  return sql::make_storage(std::make_unique<PostgresConnection>(url, redacted_url(url)));
}

}  // namespace rl::study
