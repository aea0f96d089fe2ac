#pragma once
// The PostgreSQL server that ctest starts for the tests that need one
// (tests/support/postgres_server.sh, the ctest fixture "postgres"), and fresh
// databases on it.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <pqxx/pqxx>
#include <string>

namespace rl::testing {

/// The server's URL without a database ("postgresql://rl@127.0.0.1:port"),
/// read from $RL_TEST_POSTGRES/url; "" when the tests run outside ctest.
inline std::string postgres_server() {
  const char* folder = std::getenv("RL_TEST_POSTGRES");
  if (!folder || !*folder) return "";
  std::ifstream file(std::filesystem::path(folder) / "url");
  std::string url;
  std::getline(file, url);
  return url;
}

/// The first column of the first row of `sql` run on the database at `url`,
/// through a connection of its own; "" for no row or NULL.
inline std::string raw_postgres(const std::string& url, const std::string& sql) {
  pqxx::connection connection(url);
  pqxx::nontransaction work(connection);
  const auto result = work.exec(sql);
  if (result.empty() || result[0].empty() || result[0][0].is_null()) return "";
  return result[0][0].c_str();
}

/// The URL of a new, empty database on the server, named after `name` and
/// this process (so parallel test programs do not meet).
inline std::string fresh_postgres(const std::string& name) {
  const std::string database = "rl_" + name + "_" + std::to_string(getpid());
  const std::string maintenance = postgres_server() + "/postgres";
  raw_postgres(maintenance, "DROP DATABASE IF EXISTS " + database);
  raw_postgres(maintenance, "CREATE DATABASE " + database);
  return postgres_server() + "/" + database;
}

}  // namespace rl::testing
