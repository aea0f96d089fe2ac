#pragma once
// The runs the workshop makes: each exercise's app with its arguments, and the
// summary.json figure that says whether it reached its target.

#include <string>
#include <vector>

namespace rl::app::workshop {

/// One run of one app, and what its summary must show.
struct Exercise {
  std::string exercise;     ///< "1. Tabular Q-learning on FrozenLake"
  std::string name;         ///< folder of the run inside the report
  std::string description;  ///< what the run is
  std::string app;          ///< executable name
  std::vector<std::string> args;
  std::string metric;  ///< summary.json key
  /// The target: `metric >= threshold`, where the threshold is a number or another
  /// summary key minus a margin.
  double threshold;
  std::string threshold_key;  ///< empty: `threshold` is absolute
  bool at_most = false;       ///< `metric <= threshold` instead (a reproduced failure)
  std::vector<std::string> plots;
  bool report_only = false;  ///< no target: the figure is reported as it is
};

/// Every run, in the workshop's order.
std::vector<Exercise> exercises();

}  // namespace rl::app::workshop
