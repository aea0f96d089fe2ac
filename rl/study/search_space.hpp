#pragma once
// The search space of a hyperparameter study: named parameters, each a float
// range, an integer range on a step, or a list of choices, in the order a file
// gives them. The semantics are Optuna's distributions (FloatDistribution,
// IntDistribution, CategoricalDistribution), read from YAML:
//
//   alpha.start: {type: float, low: 0.01, high: 0.5, log: true}
//   episodes: {type: int, low: 2000, high: 20000, step: 1000}
//   tie_break: {type: categorical, choices: [first, random]}
//
// A map without `type` groups dotted keys (`alpha: {start: {type: ...}}` is
// `alpha.start`). A sampled value is a nlohmann::json: a number for float and int
// parameters (an integer for int), the choice itself for a categorical one.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "rl/config.hpp"

namespace rl::study {

/// A malformed search space: the message names the file, the line, the key and
/// the reason.
class SearchSpaceError : public ConfigError {
  using ConfigError::ConfigError;
};

enum class ParamType { kFloat, kInt, kCategorical };

/// One parameter's distribution. Build it with floating(), integer() or
/// categorical(), which validate it.
struct Param {
  ParamType type = ParamType::kFloat;
  /// Bounds, both included (float and int; integral for int). For int, `high` is
  /// rounded down onto the step (low + k * step), as Optuna does.
  double low = 0.0;
  double high = 0.0;
  /// Distance between an int parameter's values; >= 1. (Float parameters are
  /// continuous.)
  std::int64_t step = 1;
  /// Sample uniformly in log space (low > 0; int parameters then need step 1, as
  /// in Optuna).
  bool log = false;
  /// A categorical parameter's choices: scalars or flat lists of scalars.
  std::vector<nlohmann::json> choices;
  /// Points for the grid sampler (`grid: [0.1, 0.2]`): required for float
  /// parameters, optional for int ones (default: every value on the step); each
  /// lies within the bounds. Categorical parameters use their choices.
  std::vector<nlohmann::json> grid;

  /// Throws std::invalid_argument naming the problem.
  static Param floating(double low, double high, bool log = false);
  static Param integer(std::int64_t low, std::int64_t high, std::int64_t step = 1,
                       bool log = false);
  static Param categorical(std::vector<nlohmann::json> choices);

  /// Whether `value` is one this parameter can take (within the bounds, on the
  /// step, or one of the choices).
  bool contains(const nlohmann::json& value) const;
  /// Whether the parameter can take one value only (low == high, one choice):
  /// samplers then return it without drawing.
  bool is_single() const;
  /// Index of `value` among the choices, or -1.
  int choice_index(const nlohmann::json& value) const;
  /// The grid sampler's points; throws std::invalid_argument for a float
  /// parameter without a grid.
  std::vector<nlohmann::json> grid_points() const;
  /// Checks the fields; throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// One value per parameter name: a trial's parameters, a sampler's suggestion.
using Params = std::map<std::string, nlohmann::json>;

/// Parameters by name, in the order they were added.
class SearchSpace {
 public:
  /// Throws std::invalid_argument for a duplicate name or an invalid Param.
  void add(std::string name, Param param);
  /// The parameter named `name`, or nullptr.
  const Param* find(const std::string& name) const;
  /// Whether `params` has a value for every parameter, each one it can take, and
  /// no other key.
  bool contains(const Params& params) const;

  std::size_t size() const { return params_.size(); }
  bool empty() const { return params_.empty(); }
  auto begin() const { return params_.begin(); }
  auto end() const { return params_.end(); }

 private:
  std::vector<std::pair<std::string, Param>> params_;
};

/// Parses a search space from YAML text; `source` names it in errors
/// ("<source>:<line>: <key>: <reason>"). Throws SearchSpaceError.
SearchSpace parse_search_space(const std::string& yaml, const std::string& source);
/// Parses a search-space file; throws SearchSpaceError naming the file.
SearchSpace load_search_space(const std::filesystem::path& path);

/// `value` as the text a `--set key=value` override takes: numbers in their
/// shortest round-trip form, true/false, strings as they are, flat lists joined
/// by commas ("64,64"), null as "null".
std::string format_value(const nlohmann::json& value);
/// "key=value" for rl::Config::set (`alpha.start=0.1`).
std::string set_argument(const std::string& key, const nlohmann::json& value);
/// One set_argument() per parameter, in name order.
std::vector<std::string> set_arguments(const Params& params);

}  // namespace rl::study
