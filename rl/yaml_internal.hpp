#pragma once
// Inside rl_core only (it exposes yaml-cpp; not installed): YAML text parsed
// into a node, malformed text refused as `Error` naming the source and line.
// YAML is printable Unicode: text that is not UTF-8, or holds control
// characters, is refused here, where its line is known, rather than later by
// whatever writes its strings out as JSON. So is a scalar that parses to
// anything but UTF-8: yaml-cpp writes the escapes \N and \_ as the single
// Latin-1 bytes 0x85 and 0xA0.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <string>

#include "rl/parse.hpp"

namespace rl {
namespace yaml_detail {

// Where `text` holds a control character YAML does not allow (all of C0 but
// tab, line feed and carriage return, and DEL).
inline std::optional<std::size_t> first_control_character(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte < 0x20 && byte != '\t' && byte != '\n' && byte != '\r') || byte == 0x7F) return i;
  }
  return std::nullopt;
}

template <class Error>
void check_scalars(const YAML::Node& node, const std::string& source) {
  if (node.IsScalar()) {
    const std::string& value = node.Scalar();
    if (first_invalid_utf8(value) || first_control_character(value)) {
      throw Error(fmt::format(
          "{}:{}: a value that is not printable UTF-8 once its escapes are read "
          "(write the character itself rather than \\N or \\_, and no control characters)",
          source, node.Mark().line + 1));
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) check_scalars<Error>(item, source);
  } else if (node.IsMap()) {
    for (const auto& entry : node) {
      check_scalars<Error>(entry.first, source);
      check_scalars<Error>(entry.second, source);
    }
  }
}

}  // namespace yaml_detail

template <class Error>
YAML::Node parse_yaml(const std::string& yaml, const std::string& source) {
  const auto line_of = [&](std::size_t at) {
    return 1 + std::count(yaml.begin(), yaml.begin() + static_cast<long>(at), '\n');
  };
  if (const auto bad = first_invalid_utf8(yaml)) {
    throw Error(fmt::format("{}:{}: not UTF-8 text (byte 0x{:02X})", source, line_of(*bad),
                            static_cast<unsigned char>(yaml[*bad])));
  }
  if (const auto bad = yaml_detail::first_control_character(yaml)) {
    throw Error(fmt::format("{}:{}: a control character (byte 0x{:02X}) in the text", source,
                            line_of(*bad), static_cast<unsigned char>(yaml[*bad])));
  }
  try {
    YAML::Node root = YAML::Load(yaml);
    yaml_detail::check_scalars<Error>(root, source);
    return root;
  } catch (const YAML::Exception& error) {
    throw Error(fmt::format("{}:{}: malformed YAML: {}", source, error.mark.line + 1, error.msg));
  }
}

}  // namespace rl
