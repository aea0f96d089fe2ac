#pragma once
// The message of a run summary's warning with a given code ("non_finite",
// "no_video", ...), or "" if the summary has none: what tests of the
// diagnostics look for.

#include <nlohmann/json.hpp>
#include <string>

namespace rl::testing {

inline std::string warning_message(const nlohmann::json& summary, const std::string& code) {
  std::string message;
  for (const auto& warning : summary.value("warnings", nlohmann::json::array())) {
    if (warning.value("code", "") == code) message = warning.value("message", "");
  }
  return message;
}

}  // namespace rl::testing
