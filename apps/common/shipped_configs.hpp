#pragma once
// The YAML configs an app ships, compiled into it (see cmake/RlShippedConfigs.cmake).

#include <string>
#include <vector>

namespace rl::app {

struct ShippedConfig {
  std::string name;  ///< file name without .yaml
  std::string yaml;
};

/// Defined by the generated file of each app.
const std::vector<ShippedConfig>& shipped_configs();

}  // namespace rl::app
