#pragma once
// Training diagnostics. RL fails silently: a run that learns nothing looks like a
// run that is slow. Apps collect what looks wrong here, in plain words with what a
// learner could try, print it, and write it into summary.json.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace rl {

struct Warning {
  std::string code;     ///< stable identifier, e.g. "exploration_floor_before_reward"
  std::string message;  ///< what was seen, and what to try
};

class Diagnostics {
 public:
  /// Adds a warning unless one with the same code was already given.
  void warn(const std::string& code, const std::string& message);
  bool has(const std::string& code) const;
  const std::vector<Warning>& warnings() const { return warnings_; }
  /// [{"code": ..., "message": ...}, ...]
  nlohmann::json to_json() const;
  /// Prints every warning to stderr, prefixed with `program`.
  void print(const std::string& program) const;

 private:
  std::vector<Warning> warnings_;
};

}  // namespace rl
