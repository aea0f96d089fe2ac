// Storage URLs, with SQLAlchemy's (and so Optuna's) rules: which database a
// study's --storage names.

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <stdexcept>

#include "rl/study/sql_connection_internal.hpp"
#include "rl/study/storage.hpp"

namespace rl::study {

std::string redacted_url(const std::string& url) {
  std::string shown = url;
  const auto scheme_end = shown.find("://");
  if (scheme_end == std::string::npos) return shown;
  const auto authority = scheme_end + 3;
  const auto at = shown.find('@', authority);
  const auto slash = shown.find('/', authority);
  if (at != std::string::npos && (slash == std::string::npos || at < slash)) {
    shown = shown.substr(0, authority) + "***" + shown.substr(at);
  }
  // libpq also takes the password as a parameter: ...?password=secret&...
  for (auto at_key = shown.find("password="); at_key != std::string::npos;
       at_key = shown.find("password=", at_key + 1)) {
    const auto value = at_key + std::string("password=").size();
    const auto end = std::min(shown.find('&', value), shown.size());
    shown.replace(value, end - value, "***");
  }
  return shown;
}

namespace {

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

constexpr const char* kStorageForms =
    "sqlite:///relative/path.db, sqlite:////absolute/path.db, a file path or "
    "postgresql://user:password@host:port/database";

}  // namespace

std::unique_ptr<StudyStorage> open_storage(const std::string& url) {
  if (url.empty()) {
    throw std::invalid_argument(fmt::format("the storage URL is empty; use {}", kStorageForms));
  }
  const auto scheme = url_scheme(url);
  if (!scheme) {
    if (url.rfind("sqlite:", 0) == 0) {
      throw std::invalid_argument(
          fmt::format("storage URL '{}' is not a SQLite URL; use {}", url, kStorageForms));
    }
    return open_sqlite_storage(url);  // a plain file path
  }
  if (*scheme == "postgresql" || *scheme == "postgres") return open_postgres_storage(url);
  if (scheme->rfind("postgresql+", 0) == 0) {
    // SQLAlchemy's (and so Optuna's) "postgresql+psycopg2://...": the driver is Python's.
    return open_postgres_storage("postgresql" + url.substr(url.find("://")));
  }
  if (*scheme != "sqlite") {
    throw std::invalid_argument(fmt::format("storage URL '{}' has an unknown scheme '{}'; use {}",
                                            redacted_url(url), *scheme, kStorageForms));
  }
  const std::string rest = url.substr(scheme->size() + 3);  // after "sqlite://"
  if (rest.empty()) {
    throw std::invalid_argument(fmt::format(
        "storage URL '{}' names an in-memory database, which workers cannot share; use {}", url,
        kStorageForms));
  }
  if (rest.front() != '/') {
    throw std::invalid_argument(
        fmt::format("storage URL '{}' names a host ('{}'); SQLite URLs have none: use {}",
                    redacted_url(url), rest.substr(0, rest.find('/')), kStorageForms));
  }
  const std::string path =
      rest.substr(1);  // "sqlite:///a.db" -> "a.db", "sqlite:////a.db" -> "/a.db"
  if (path.empty()) {
    throw std::invalid_argument(
        fmt::format("storage URL '{}' has no file path; use {}", url, kStorageForms));
  }
  if (path == ":memory:") {
    throw std::invalid_argument(fmt::format(
        "storage URL '{}' names an in-memory database, which workers cannot share; use {}", url,
        kStorageForms));
  }
  if (path.find('?') != std::string::npos) {
    throw std::invalid_argument(
        fmt::format("storage URL '{}' has a query ('?...'), which is not supported; use {}", url,
                    kStorageForms));
  }
  return open_sqlite_storage(path);
}

}  // namespace rl::study
