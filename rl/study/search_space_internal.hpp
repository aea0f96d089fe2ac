#pragma once
// Inside rl_core only (it exposes yaml-cpp; not installed): a search space parsed from a node
// of a larger YAML document, so that errors keep that document's line numbers
// (the study file's `params:`).

#include <yaml-cpp/yaml.h>

#include <string>

#include "rl/study/search_space.hpp"

namespace rl::study {

/// As parse_search_space(), from an already parsed map node.
SearchSpace parse_search_space_node(const YAML::Node& node, const std::string& source);

}  // namespace rl::study
