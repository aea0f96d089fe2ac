#pragma once
// Inside rl_core only (it exposes yaml-cpp; not installed): YAML text parsed
// into a node, malformed text refused as `Error` naming the source and line.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <string>

namespace rl {

template <class Error>
YAML::Node parse_yaml(const std::string& yaml, const std::string& source) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& error) {
    throw Error(fmt::format("{}:{}: malformed YAML: {}", source, error.mark.line + 1, error.msg));
  }
}

}  // namespace rl
