#include "rl/parse.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace rl {
namespace {
std::string trim(const std::string& text) {
  auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}
std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}
}  // namespace

std::optional<bool> parse_bool(const std::string& text) {
  const std::string value = lower(trim(text));
  if (value == "true" || value == "yes" || value == "on" || value == "1") return true;
  if (value == "false" || value == "no" || value == "off" || value == "0") return false;
  return std::nullopt;
}

std::optional<std::int64_t> parse_int(const std::string& text) {
  const std::string value = trim(text);
  if (value.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long parsed = std::strtoll(value.c_str(), &end, 10);
  if (errno == ERANGE || end != value.c_str() + value.size()) return std::nullopt;
  return parsed;
}

std::optional<double> parse_double(const std::string& text) {
  const std::string value = trim(text);
  if (value.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (errno == ERANGE || end != value.c_str() + value.size()) return std::nullopt;
  return parsed;
}

std::vector<std::string> split_list(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(separator, begin);
    items.push_back(trim(text.substr(begin, end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return items;
}

std::optional<std::size_t> first_invalid_utf8(const std::string& text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char lead = byte(i);
    if (lead < 0x80) {
      ++i;
      continue;
    }
    // The sequence's length and the range its second byte must fall in
    // (which rules out overlong forms, surrogates and code points past U+10FFFF).
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;
    if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;
      if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;
      if (lead == 0xF4) high = 0x8F;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    if (byte(i + 1) < low || byte(i + 1) > high) return i;
    for (std::size_t k = 2; k < length; ++k) {
      if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return i;
    }
    i += length;
  }
  return std::nullopt;
}

std::pair<std::string, std::string> split_assignment(const std::string& text,
                                                     const std::string& what) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw std::invalid_argument(what + ": expected key=value, got '" + text + "'");
  }
  return {trim(text.substr(0, equals)), trim(text.substr(equals + 1))};
}

void KwargReader::fail(const std::string& key, const std::string& problem) const {
  const auto found = kwargs_.find(key);
  const std::string shown = found == kwargs_.end() ? key : key + "=" + found->second;
  throw std::invalid_argument(env_id_ + ": keyword " + shown + " " + problem);
}

bool KwargReader::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  if (auto value = parse_bool(kwargs_.at(key))) return *value;
  fail(key, "is not a boolean (true or false)");
}

int KwargReader::integer(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  auto value = parse_int(kwargs_.at(key));
  if (!value || *value < INT32_MIN || *value > INT32_MAX) fail(key, "is not an integer");
  return static_cast<int>(*value);
}

double KwargReader::number(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  if (auto value = parse_double(kwargs_.at(key))) return *value;
  fail(key, "is not a number");
}

std::string KwargReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? kwargs_.at(key) : fallback;
}

std::vector<double> KwargReader::numbers(const std::string& key,
                                         std::vector<double> fallback) const {
  if (!has(key)) return fallback;
  std::vector<double> values;
  for (const auto& item : split_list(kwargs_.at(key))) {
    auto value = parse_double(item);
    if (!value) fail(key, "is not a comma-separated list of numbers");
    values.push_back(*value);
  }
  return values;
}

std::optional<std::uint64_t> KwargReader::seed(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  auto value = parse_int(kwargs_.at(key));
  if (!value || *value < 0) fail(key, "is not a non-negative integer seed");
  return static_cast<std::uint64_t>(*value);
}

}  // namespace rl
