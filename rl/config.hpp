#pragma once
// Configuration files: YAML (nested maps or dotted keys) plus `--set key=value`
// overrides, bound to the fields of a plain config struct. Every key a file or an
// override names must be a bound field, and every value must parse as the field's
// type; otherwise a ConfigError names the file, the line and the key (and the
// nearest valid key, for typos). Range checks stay in each struct's validate().
//
//   TabularConfig config;
//   Config binder("frozen_lake");
//   binder.bind("alpha", &config.alpha, "learning rate");
//   binder.load_file("configs/frozen_lake/workshop.yaml");
//   binder.set("alpha=0.5");

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/parse.hpp"

namespace YAML {
class Node;
}

namespace rl {

/// A bad configuration: unknown key, malformed value or unreadable file.
class ConfigError : public std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class Config {
 public:
  explicit Config(std::string name) : name_(std::move(name)) {}

  void bind(const std::string& key, double* field, std::string help);
  void bind(const std::string& key, int* field, std::string help);
  void bind(const std::string& key, std::int64_t* field, std::string help);
  void bind(const std::string& key, bool* field, std::string help);
  void bind(const std::string& key, std::string* field, std::string help);
  /// A string restricted to `choices`.
  void bind_choice(const std::string& key, std::string* field, std::vector<std::string> choices,
                   std::string help);
  /// A list of integers: `key: [64, 64]` in YAML, `key=64,64` (or `key=[64,64]`) with
  /// set(). An empty list is refused.
  void bind(const std::string& key, std::vector<int>* field, std::string help);
  void bind(const std::string& key, std::vector<double>* field, std::string help);
  /// A map of strings (env keywords): `key: {a: 1}` in YAML, `key.a=1` with set().
  void bind(const std::string& key, Kwargs* field, std::string help);
  /// A number that stands for a group of dotted keys: `key: 0.5` (or `key=0.5`)
  /// calls `assign`, while `key: {start: 1, ...}` and `key.start=1` reach the
  /// group's own keys. It is not written by to_yaml(): the group's keys are.
  /// (A schedule's `learning_rate: 3e-4` means the constant 3e-4.)
  void bind_shorthand(const std::string& key, std::function<void(double)> assign, std::string help);

  /// Skips keys that are not bound instead of rejecting them: for reading one
  /// key ahead of the rest (which algorithm's keys to bind).
  void ignore_unknown_keys() { ignore_unknown_ = true; }

  /// Applies a YAML file's keys; throws ConfigError naming file, line and key.
  void load_file(const std::filesystem::path& path);
  /// Applies YAML text; `source` names it in errors.
  void load_string(const std::string& yaml, const std::string& source);
  /// Applies one "key=value" override.
  void set(const std::string& assignment);

  /// The current values as YAML, nested by the dots in the keys.
  std::string to_yaml() const;
  /// Key, current value and help text of every field, for --help output.
  std::string describe() const;
  std::vector<std::string> keys() const;

 private:
  struct Field {
    std::string key;
    std::string help;
    bool is_map = false;
    std::function<void(const std::string& text, const std::string& where)> assign;
    std::function<std::string()> show;
    Kwargs* map = nullptr;
    bool shorthand = false;  ///< bind_shorthand: assignable, not written out
  };

  void add(Field field);
  Field* find(const std::string& key);
  void apply_node(const YAML::Node& node, const std::string& prefix, const std::string& source);
  /// Throws naming the key and the closest valid one (unless ignore_unknown_keys()).
  void unknown_key(const std::string& key, const std::string& where) const;

  std::string name_;
  std::vector<Field> fields_;
  bool ignore_unknown_ = false;
};

}  // namespace rl
