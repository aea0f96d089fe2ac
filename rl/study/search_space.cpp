#include "rl/study/search_space.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "rl/files.hpp"
#include "rl/parse.hpp"
#include "rl/study/search_space_internal.hpp"
#include "rl/yaml_internal.hpp"

namespace rl::study {
namespace {

/// A problem found by check(): the field it concerns ("low", "grid") and why.
struct Problem {
  std::string field;
  std::string reason;
};

bool is_integral(double value) { return std::isfinite(value) && std::floor(value) == value; }

std::optional<double> json_number(const nlohmann::json& value) {
  if (!value.is_number()) return std::nullopt;
  return value.get<double>();
}

std::optional<Problem> check_bounds(const Param& param) {
  if (!std::isfinite(param.low))
    return Problem{"low", fmt::format("low {} is not finite", param.low)};
  if (!std::isfinite(param.high))
    return Problem{"high", fmt::format("high {} is not finite", param.high)};
  if (param.low > param.high)
    return Problem{"high", fmt::format("low {} is above high {}", param.low, param.high)};
  if (param.log && param.low <= 0.0) {
    return Problem{"low", fmt::format("a log scale needs low > 0, got low {}", param.low)};
  }
  return std::nullopt;
}

std::optional<Problem> check(const Param& param) {
  switch (param.type) {
    case ParamType::kFloat:
      if (auto problem = check_bounds(param)) return problem;
      break;
    case ParamType::kInt:
      if (!is_integral(param.low))
        return Problem{"low", fmt::format("low {} is not an integer", param.low)};
      if (!is_integral(param.high))
        return Problem{"high", fmt::format("high {} is not an integer", param.high)};
      if (param.step <= 0)
        return Problem{"step", fmt::format("step must be positive, got {}", param.step)};
      if (auto problem = check_bounds(param)) return problem;
      if (param.log && param.step != 1) {
        return Problem{"step", fmt::format("a log scale needs step 1, got {}", param.step)};
      }
      break;
    case ParamType::kCategorical:
      if (param.choices.empty()) return Problem{"choices", "choices must not be empty"};
      for (std::size_t i = 0; i < param.choices.size(); ++i) {
        const auto& choice = param.choices[i];
        const bool flat_list =
            choice.is_array() && std::all_of(choice.begin(), choice.end(),
                                             [](const auto& item) { return item.is_primitive(); });
        if (!choice.is_primitive() && !flat_list) {
          return Problem{"choices",
                         fmt::format("choice {} is not a scalar or a flat list", choice.dump())};
        }
        for (std::size_t j = 0; j < i; ++j) {
          if (param.choices[j] == choice)
            return Problem{"choices", fmt::format("choice {} appears twice", choice.dump())};
        }
      }
      if (!param.grid.empty())
        return Problem{"grid", "a categorical parameter's grid is its choices"};
      break;
  }
  for (std::size_t i = 0; i < param.grid.size(); ++i) {
    if (!param.contains(param.grid[i])) {
      return Problem{"grid", fmt::format("grid point {} is outside the parameter's range",
                                         param.grid[i].dump())};
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (param.grid[j] == param.grid[i])
        return Problem{"grid", fmt::format("grid point {} appears twice", param.grid[i].dump())};
    }
  }
  return std::nullopt;
}

}  // namespace

Param Param::floating(double low, double high, bool log) {
  Param param;
  param.type = ParamType::kFloat;
  param.low = low;
  param.high = high;
  param.log = log;
  param.validate();
  return param;
}

Param Param::integer(std::int64_t low, std::int64_t high, std::int64_t step, bool log) {
  Param param;
  param.type = ParamType::kInt;
  param.low = static_cast<double>(low);
  param.high = static_cast<double>(high);
  param.step = step;
  param.log = log;
  param.validate();
  // Optuna's rule: a range that is not a whole number of steps loses its top.
  param.high = static_cast<double>(low + (high - low) / step * step);
  return param;
}

Param Param::categorical(std::vector<nlohmann::json> choices) {
  Param param;
  param.type = ParamType::kCategorical;
  param.choices = std::move(choices);
  param.validate();
  return param;
}

void Param::validate() const {
  if (auto problem = check(*this)) throw std::invalid_argument(problem->reason);
}

bool Param::contains(const nlohmann::json& value) const {
  if (type == ParamType::kCategorical) return choice_index(value) >= 0;
  const auto number = json_number(value);
  if (!number || !(*number >= low && *number <= high)) return false;
  if (type == ParamType::kFloat) return true;
  return is_integral(*number) && std::fmod(*number - low, static_cast<double>(step)) == 0.0;
}

bool Param::is_single() const {
  return type == ParamType::kCategorical ? choices.size() == 1 : low == high;
}

int Param::choice_index(const nlohmann::json& value) const {
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == value) return static_cast<int>(i);
  }
  return -1;
}

std::vector<nlohmann::json> Param::grid_points() const {
  if (type == ParamType::kCategorical) return choices;
  if (!grid.empty()) return grid;
  if (type == ParamType::kFloat) {
    throw std::invalid_argument(
        "a float parameter needs a grid (grid: [...]) for the grid sampler");
  }
  std::vector<nlohmann::json> points;
  const auto first = static_cast<std::int64_t>(low);
  const auto last = static_cast<std::int64_t>(high);
  for (std::int64_t value = first; value <= last; value += step) points.emplace_back(value);
  return points;
}

void SearchSpace::add(std::string name, Param param) {
  if (name.empty()) throw std::invalid_argument("a parameter needs a name");
  if (find(name)) throw std::invalid_argument("parameter '" + name + "' is defined twice");
  param.validate();
  params_.emplace_back(std::move(name), std::move(param));
}

const Param* SearchSpace::find(const std::string& name) const {
  for (const auto& [key, param] : params_) {
    if (key == name) return &param;
  }
  return nullptr;
}

bool SearchSpace::contains(const Params& params) const {
  if (params.size() != params_.size()) return false;
  for (const auto& [name, param] : params_) {
    const auto found = params.find(name);
    if (found == params.end() || !param.contains(found->second)) return false;
  }
  return true;
}

// ---- YAML ----------------------------------------------------------------------

namespace {

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  void parse_group(const YAML::Node& node, const std::string& prefix, SearchSpace& space) const {
    for (const auto& item : node) {
      const std::string name = prefix + item.first.as<std::string>();
      const YAML::Node& value = item.second;
      if (!value.IsMap() || value.size() == 0) {
        fail(item.first, name,
             "expected a parameter such as {type: float, low: 0.01, high: 0.5} or a group of them");
      }
      if (value["type"]) {
        if (space.find(name)) fail(item.first, name, "defined twice");
        space.add(name, parse_param(value, name));
        continue;
      }
      for (const auto& child : value) {
        if (!child.second.IsMap()) {
          fail(value, name, "a parameter needs a type (float, int or categorical)");
        }
      }
      parse_group(value, name + ".", space);
    }
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& name,
                         const std::string& reason) const {
    const auto mark = node.Mark();
    const std::string where =
        mark.line >= 0 ? fmt::format("{}:{}", source_, mark.line + 1) : source_;
    throw SearchSpaceError(fmt::format("{}: {}: {}", where, name, reason));
  }

  std::string scalar(const YAML::Node& node, const std::string& name,
                     const std::string& field) const {
    if (!node.IsScalar()) fail(node, name, field + " must be a single value");
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& name, const std::string& field) const {
    const auto value = parse_double(scalar(node, name, field));
    if (!value || !std::isfinite(*value)) {
      fail(node, name, fmt::format("{} = '{}' is not a finite number", field, node.Scalar()));
    }
    return *value;
  }

  std::int64_t integer(const YAML::Node& node, const std::string& name,
                       const std::string& field) const {
    const auto value = parse_int(scalar(node, name, field));
    if (!value) fail(node, name, fmt::format("{} = '{}' is not an integer", field, node.Scalar()));
    return *value;
  }

  bool boolean(const YAML::Node& node, const std::string& name, const std::string& field) const {
    const std::string text = scalar(node, name, field);
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
    fail(node, name, fmt::format("{} = '{}' is not true or false", field, text));
  }

  // A YAML scalar as JSON, by YAML 1.2's core schema: quoted text stays a string;
  // plain text is null, an integer, a finite number, a boolean, or else a string.
  static nlohmann::json scalar_json(const YAML::Node& node) {
    const std::string& text = node.Scalar();
    if (node.Tag() == "!") return text;
    if (text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL") {
      return nullptr;
    }
    if (const auto value = parse_int(text)) return *value;
    if (const auto value = parse_double(text); value && std::isfinite(*value)) return *value;
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
    return text;
  }

  std::vector<nlohmann::json> values(const YAML::Node& node, const std::string& name,
                                     const std::string& field) const {
    if (!node.IsSequence()) fail(node, name, field + " must be a list ([a, b, ...])");
    std::vector<nlohmann::json> result;
    for (const auto& element : node) {
      if (element.IsNull()) {  // `null`, `~` or nothing
        result.emplace_back(nullptr);
      } else if (element.IsScalar()) {
        result.push_back(scalar_json(element));
      } else if (element.IsSequence()) {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& item : element) {
          if (item.IsNull()) {
            list.push_back(nullptr);
          } else if (item.IsScalar()) {
            list.push_back(scalar_json(item));
          } else {
            fail(item, name, field + " may hold scalars or flat lists only");
          }
        }
        result.push_back(std::move(list));
      } else {
        fail(element, name, field + " may hold scalars or flat lists only");
      }
    }
    return result;
  }

  Param parse_param(const YAML::Node& node, const std::string& name) const {
    const YAML::Node type_node = node["type"];
    const std::string type = scalar(type_node, name, "type");
    std::vector<std::string> fields;
    Param param;
    if (type == "float") {
      param.type = ParamType::kFloat;
      fields = {"type", "low", "high", "log", "grid"};
    } else if (type == "int") {
      param.type = ParamType::kInt;
      fields = {"type", "low", "high", "step", "log", "grid"};
    } else if (type == "categorical") {
      param.type = ParamType::kCategorical;
      fields = {"type", "choices"};
    } else {
      fail(type_node, name,
           fmt::format("unknown type '{}' (float, int or categorical)", type_node.Scalar()));
    }
    for (const auto& item : node) {
      const std::string field = item.first.as<std::string>();
      if (std::find(fields.begin(), fields.end(), field) == fields.end()) {
        fail(item.first, name,
             fmt::format("unknown field '{}' for a {} parameter (fields: {})", field, type,
                         fmt::join(fields, ", ")));
      }
    }
    auto required = [&](const char* field) {
      const YAML::Node value = node[field];
      if (!value) fail(node, name, fmt::format("a {} parameter needs {}", type, field));
      return value;
    };

    if (param.type == ParamType::kCategorical) {
      param.choices = values(required("choices"), name, "choices");
    } else if (param.type == ParamType::kFloat) {
      param.low = number(required("low"), name, "low");
      param.high = number(required("high"), name, "high");
    } else {
      param.low = static_cast<double>(integer(required("low"), name, "low"));
      param.high = static_cast<double>(integer(required("high"), name, "high"));
      if (node["step"]) param.step = integer(node["step"], name, "step");
    }
    if (node["log"]) param.log = boolean(node["log"], name, "log");
    if (node["grid"]) {
      param.grid = values(node["grid"], name, "grid");
      if (param.grid.empty()) fail(node["grid"], name, "grid must not be empty");
    }
    // Round an int's top onto its step before the grid is checked against it.
    if (param.type == ParamType::kInt && param.step > 0 && param.high >= param.low) {
      const auto low = static_cast<std::int64_t>(param.low);
      const auto high = static_cast<std::int64_t>(param.high);
      param.high = static_cast<double>(low + (high - low) / param.step * param.step);
    }
    if (const auto problem = check(param)) {
      const YAML::Node field = node[problem->field];
      fail(field ? field : node, name, problem->reason);
    }
    return param;
  }

  std::string source_;
};

}  // namespace

SearchSpace parse_search_space(const std::string& yaml, const std::string& source) {
  const YAML::Node root = parse_yaml<SearchSpaceError>(yaml, source);
  return parse_search_space_node(root, source);
}

SearchSpace parse_search_space_node(const YAML::Node& root, const std::string& source) {
  if (root.IsNull()) throw SearchSpaceError(source + ": the search space is empty");
  if (!root.IsMap())
    throw SearchSpaceError(source + ": a search space must be a map of parameters");
  SearchSpace space;
  try {
    Parser(source).parse_group(root, "", space);
  } catch (const YAML::Exception& error) {
    throw SearchSpaceError(fmt::format("{}:{}: {}", source, error.mark.line + 1, error.msg));
  } catch (const SearchSpaceError&) {
    throw;
  } catch (const std::invalid_argument& error) {  // a name defined twice
    throw SearchSpaceError(source + ": " + error.what());
  }
  return space;
}

SearchSpace load_search_space(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_text_file(path);
  } catch (const std::runtime_error& error) {
    throw SearchSpaceError(error.what());
  }
  return parse_search_space(text, path.string());
}

// ---- --set ---------------------------------------------------------------------

std::string format_value(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case nlohmann::json::value_t::number_integer:
      return std::to_string(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return std::to_string(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return fmt::format("{}", value.get<double>());  // shortest text that reads back the same
    case nlohmann::json::value_t::string:
      return value.get<std::string>();
    case nlohmann::json::value_t::array: {
      std::vector<std::string> items;
      for (const auto& item : value) {
        if (item.is_structured()) {
          throw std::invalid_argument("format_value: nested list " + value.dump());
        }
        items.push_back(format_value(item));
      }
      return fmt::format("{}", fmt::join(items, ","));
    }
    default:
      throw std::invalid_argument("format_value: no --set form for " + value.dump());
  }
}

std::string set_argument(const std::string& key, const nlohmann::json& value) {
  return key + "=" + format_value(value);
}

std::vector<std::string> set_arguments(const Params& params) {
  std::vector<std::string> arguments;
  for (const auto& [key, value] : params) arguments.push_back(set_argument(key, value));
  return arguments;
}

}  // namespace rl::study
