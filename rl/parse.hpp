#pragma once
// Strict parsing of scalar values from text (command lines, YAML, env keywords):
// the whole text must be the value, so "1.5x", "" and "yes please" are rejected
// rather than read as 1.5, 0 or true.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rl {

std::optional<bool> parse_bool(const std::string& text);  // true/false, yes/no, on/off, 1/0
std::optional<std::int64_t> parse_int(const std::string& text);
std::optional<double> parse_double(const std::string& text);  // finite or inf/nan spelled out
/// Comma-separated values: "1,2,3" -> {"1","2","3"}; spaces around items are trimmed.
std::vector<std::string> split_list(const std::string& text, char separator = ',');

/// "key=value" -> {key, value}; throws std::invalid_argument naming `what` if there is
/// no '=' or the key is empty.
/// Where `text` stops being well-formed UTF-8 (an invalid, overlong or
/// truncated sequence, a surrogate, or a code point past U+10FFFF); nullopt if
/// it is UTF-8 throughout.
std::optional<std::size_t> first_invalid_utf8(const std::string& text);

std::pair<std::string, std::string> split_assignment(const std::string& text,
                                                     const std::string& what);

/// Keyword arguments of an env, as `rl_env --kw key=value` and `rl::make` take them.
using Kwargs = std::map<std::string, std::string>;

/// Reads typed keyword values for one env; a malformed value is a
/// std::invalid_argument naming the env, the keyword and what was expected.
class KwargReader {
 public:
  KwargReader(std::string env_id, const Kwargs& kwargs)
      : env_id_(std::move(env_id)), kwargs_(kwargs) {}

  bool has(const std::string& key) const { return kwargs_.count(key) != 0; }
  bool boolean(const std::string& key, bool fallback) const;
  int integer(const std::string& key, int fallback) const;
  double number(const std::string& key, double fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback) const;
  std::optional<std::uint64_t> seed(const std::string& key) const;

  /// Throws std::invalid_argument: "<env>: keyword <key>=<value> <problem>".
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  std::string env_id_;
  const Kwargs& kwargs_;
};

}  // namespace rl
