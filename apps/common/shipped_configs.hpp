#pragma once
// The YAML configs an app ships, compiled into it (see cmake/RlShippedConfigs.cmake).

#include <string>
#include <vector>

namespace rl::app {

struct ShippedConfig {
  std::string name;  ///< file name without .yaml
  std::string yaml;
};

using ShippedConfigs = std::vector<ShippedConfig>;

// Each app's generated file defines rl::app::<app>::shipped_configs().

}  // namespace rl::app
