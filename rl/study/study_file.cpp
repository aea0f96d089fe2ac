#include "rl/study/study_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/study/search_space_internal.hpp"
#include "rl/yaml_internal.hpp"

namespace rl::study {
namespace {

const std::vector<std::string> kSamplers{"grid", "random", "tpe"};
const std::vector<std::string> kPruners{"none", "median", "successive_halving"};

/// Reads one study file, naming its source and line in every error.
class StudyFileParser {
 public:
  StudyFileParser(const YAML::Node& root, std::string source)
      : root_(root), source_(std::move(source)) {}

  StudyFile parse() const {
    static const std::set<std::string> known{
        "name",      "app",       "config",          "env_kwargs", "sets",
        "objective", "direction", "seeds_per_trial", "trials",     "sampler",
        "pruner",    "seed",      "fresh_seeds",     "report",     "params"};
    for (const auto& item : root_) {
      const auto key = item.first.as<std::string>();
      if (!known.count(key)) {
        fail(item.first, key,
             fmt::format("unknown field; a study file has {}", fmt::join(known, ", ")));
      }
    }
    StudyFile file;
    file.source = source_;
    file.name = text("name");
    file.app = text("app");
    if (root_["config"]) file.config = text("config");
    if (const auto kwargs = root_["env_kwargs"]) {
      if (!kwargs.IsMap() && !kwargs.IsNull()) fail(kwargs, "env_kwargs", "must be a map");
      for (const auto& item : kwargs) {
        file.env_kwargs[item.first.as<std::string>()] = item.second.as<std::string>();
      }
    }
    if (const auto sets = root_["sets"]) {
      if (!sets.IsSequence()) fail(sets, "sets", "must be a list of key=value");
      for (const auto& set : sets) {
        const auto assignment = set.as<std::string>();
        if (assignment.find('=') == std::string::npos || assignment.front() == '=') {
          fail(set, "sets", fmt::format("'{}' is not key=value", assignment));
        }
        file.sets.push_back(assignment);
      }
    }
    file.objective = text("objective");
    file.direction = choice("direction", {"minimize", "maximize"}) == "minimize"
                         ? Direction::kMinimize
                         : Direction::kMaximize;
    file.seeds_per_trial = count("seeds_per_trial", 1, 1);
    file.trials = count("trials", -1, 1);
    if (root_["sampler"]) file.sampler = choice("sampler", kSamplers);
    if (root_["pruner"]) file.pruner = choice("pruner", kPruners);
    if (const auto seed = root_["seed"]) file.seed = number<std::uint64_t>(seed, "seed");
    file.fresh_seeds = count("fresh_seeds", 10, 0);
    if (const auto report = root_["report"]) {
      if (!report.IsSequence()) fail(report, "report", "must be a list of summary keys");
      for (const auto& key : report) {
        if (!key.IsScalar() || key.Scalar().empty()) {
          fail(key, "report", "each entry must be a summary key");
        }
        file.report.push_back(key.Scalar());
      }
    }
    const auto params = root_["params"];
    if (!params) fail(root_, "params", "missing: the search space to tune");
    file.params = parse_search_space_node(params, source_);
    if (file.sampler == "grid") {
      for (const auto& [key, param] : file.params) {
        if (param.type == ParamType::kFloat && param.grid.empty()) {
          fail(params, key, "the grid sampler needs a float parameter's points: grid: [...]");
        }
      }
    }
    return file;
  }

 private:
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& reason) const {
    throw ConfigError(fmt::format("{}:{}: {}: {}", source_, node.Mark().line + 1, key, reason));
  }

  template <class T>
  T number(const YAML::Node& node, const std::string& key) const {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("'{}' is not a whole number", node.Scalar()));
    }
  }

  std::string text(const std::string& key) const {
    const auto node = root_[key];
    if (!node) fail(root_, key, "missing");
    if (!node.IsScalar() || node.Scalar().empty()) fail(node, key, "must be a non-empty string");
    return node.Scalar();
  }

  std::string choice(const std::string& key, const std::vector<std::string>& choices) const {
    const std::string value = text(key);
    if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
      fail(root_[key], key, fmt::format("'{}' is not one of {}", value, fmt::join(choices, ", ")));
    }
    return value;
  }

  /// A whole number >= `minimum`; `fallback` if absent (-1: required).
  int count(const std::string& key, int fallback, int minimum) const {
    const auto node = root_[key];
    if (!node) {
      if (fallback < 0) fail(root_, key, "missing");
      return fallback;
    }
    const int value = number<int>(node, key);
    if (value < minimum)
      fail(node, key, fmt::format("must be at least {}, got {}", minimum, value));
    return value;
  }

  const YAML::Node& root_;
  std::string source_;
};

}  // namespace

nlohmann::json StudyFile::spec() const {
  nlohmann::json space = nlohmann::json::object();
  for (const auto& [key, param] : params) {
    space[key] = {{"type", static_cast<int>(param.type)},
                  {"low", param.low},
                  {"high", param.high},
                  {"step", param.step},
                  {"log", param.log},
                  {"choices", param.choices},
                  {"grid", param.grid}};
  }
  return {{"name", name},
          {"app", app},
          {"config", config},
          {"env_kwargs", env_kwargs},
          {"sets", sets},
          {"objective", objective},
          {"direction", to_string(direction)},
          {"seeds_per_trial", seeds_per_trial},
          {"trials", trials},
          {"sampler", sampler},
          {"pruner", pruner},
          {"seed", seed},
          {"fresh_seeds", fresh_seeds},
          {"params", space}};
}

StudyFile parse_study_file(const std::string& yaml, const std::string& source) {
  const YAML::Node root = parse_yaml<ConfigError>(yaml, source);
  if (!root.IsMap()) throw ConfigError(source + ": a study file is a map of fields");
  try {
    return StudyFileParser(root, source).parse();
  } catch (const YAML::Exception& error) {
    throw ConfigError(fmt::format("{}:{}: {}", source, error.mark.line + 1, error.msg));
  }
}

StudyFile load_study_file(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_text_file(path);
  } catch (const std::runtime_error& error) {
    throw ConfigError(error.what());
  }
  return parse_study_file(text, path.string());
}

}  // namespace rl::study
