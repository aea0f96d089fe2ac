#include "rl/config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "rl/files.hpp"
#include "rl/yaml_internal.hpp"

namespace rl {
namespace {

// Levenshtein distance, to suggest the key a typo meant.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string where_in(const std::string& source, const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? fmt::format("{}:{}", source, mark.line + 1) : source;
}

template <class T, class Parse>
std::function<void(const std::string&, const std::string&)> assigner(const std::string& key,
                                                                     T* field, Parse parse,
                                                                     const char* expected) {
  return [=](const std::string& text, const std::string& where) {
    auto value = parse(text);
    if (!value) {
      throw ConfigError(fmt::format("{}: {} = '{}' is not {}", where, key, text, expected));
    }
    *field = static_cast<T>(*value);
  };
}

// A list's items. `--set` writes a list as `64,64`; the YAML flow form
// `[64, 64]` is taken too, since that is how a config file spells the value.
std::vector<std::string> list_items(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  std::string body = text.substr(first, last - first + 1);
  if (body.size() >= 2 && body.front() == '[' && body.back() == ']') {
    body = body.substr(1, body.size() - 2);
    if (body.find_first_not_of(" \t") == std::string::npos) return {};
  }
  return split_list(body);
}

}  // namespace

void Config::add(Field field) {
  if (find(field.key)) throw std::logic_error("Config: key bound twice: " + field.key);
  fields_.push_back(std::move(field));
}

Config::Field* Config::find(const std::string& key) {
  for (auto& field : fields_) {
    if (field.key == key) return &field;
  }
  return nullptr;
}

void Config::bind(const std::string& key, double* field, std::string help) {
  add({key, std::move(help), false, assigner(key, field, parse_double, "a number"),
       [field] { return fmt::format("{}", *field); }});
}

void Config::bind(const std::string& key, int* field, std::string help) {
  auto parse = [](const std::string& text) -> std::optional<std::int64_t> {
    auto value = parse_int(text);
    if (value && (*value < INT32_MIN || *value > INT32_MAX)) return std::nullopt;
    return value;
  };
  add({key, std::move(help), false, assigner(key, field, parse, "an integer"),
       [field] { return std::to_string(*field); }});
}

void Config::bind(const std::string& key, std::int64_t* field, std::string help) {
  add({key, std::move(help), false, assigner(key, field, parse_int, "an integer"),
       [field] { return std::to_string(*field); }});
}

void Config::bind(const std::string& key, bool* field, std::string help) {
  add({key, std::move(help), false, assigner(key, field, parse_bool, "true or false"),
       [field] { return *field ? std::string("true") : std::string("false"); }});
}

void Config::bind(const std::string& key, std::string* field, std::string help) {
  add({key, std::move(help), false,
       [field](const std::string& text, const std::string&) { *field = text; },
       [field] { return *field; }});
}

void Config::bind_choice(const std::string& key, std::string* field,
                         std::vector<std::string> choices, std::string help) {
  help += fmt::format(" ({})", fmt::join(choices, " | "));
  add({key, std::move(help), false,
       [key, field, choices](const std::string& text, const std::string& where) {
         if (std::find(choices.begin(), choices.end(), text) == choices.end()) {
           throw ConfigError(fmt::format("{}: {} = '{}' is not one of {}", where, key, text,
                                         fmt::join(choices, ", ")));
         }
         *field = text;
       },
       [field] { return *field; }});
}

void Config::bind(const std::string& key, std::vector<int>* field, std::string help) {
  add({key, std::move(help), false,
       [key, field](const std::string& text, const std::string& where) {
         std::vector<int> values;
         const auto items = list_items(text);
         if (items.empty()) {
           throw ConfigError(fmt::format("{}: {} = '{}' is an empty list", where, key, text));
         }
         for (const auto& item : items) {
           const auto value = parse_int(item);
           if (!value || *value < INT32_MIN || *value > INT32_MAX) {
             throw ConfigError(
                 fmt::format("{}: {} = '{}' is not a list of integers", where, key, text));
           }
           values.push_back(static_cast<int>(*value));
         }
         *field = values;
       },
       [field] { return fmt::format("{}", fmt::join(*field, ",")); }});
}

void Config::bind(const std::string& key, std::vector<double>* field, std::string help) {
  add({key, std::move(help), false,
       [key, field](const std::string& text, const std::string& where) {
         std::vector<double> values;
         for (const auto& item : list_items(text)) {
           const auto value = parse_double(item);
           if (!value || !std::isfinite(*value)) {
             throw ConfigError(
                 fmt::format("{}: {} = '{}' is not a list of finite numbers", where, key, text));
           }
           values.push_back(*value);
         }
         *field = values;
       },
       [field] { return fmt::format("{}", fmt::join(*field, ",")); }});
}

void Config::bind(const std::string& key, Kwargs* field, std::string help) {
  Field entry{key, std::move(help), true, nullptr, nullptr, field};
  add(std::move(entry));
}

void Config::bind_shorthand(const std::string& key, std::function<void(double)> assign,
                            std::string help) {
  Field entry{key,
              std::move(help),
              false,
              [key, assign](const std::string& text, const std::string& where) {
                const auto value = parse_double(text);
                if (!value) {
                  throw ConfigError(fmt::format("{}: {} = '{}' is not a number", where, key, text));
                }
                assign(*value);
              },
              [] { return std::string(); },
              nullptr,
              true};
  add(std::move(entry));
}

void Config::unknown_key(const std::string& key, const std::string& where) const {
  if (ignore_unknown_) return;
  // Suggest a close key, or a close group of keys ("alpah" -> the "alpha." keys).
  std::string hint;
  std::size_t best = 3;  // suggest only close matches
  for (const auto& field : fields_) {
    const std::size_t distance = edit_distance(key, field.key);
    if (distance < best) best = distance, hint = fmt::format(" (did you mean '{}'?)", field.key);
    const auto dot = field.key.find('.');
    if (dot == std::string::npos) continue;
    const std::string group = field.key.substr(0, dot);
    const std::size_t group_distance = edit_distance(key, group);
    if (group_distance < best) {
      best = group_distance;
      hint = fmt::format(" (did you mean one of the '{}.' keys, such as '{}'?)", group, field.key);
    }
  }
  throw ConfigError(fmt::format("{}: unknown key '{}' for {}{}; valid keys: {}", where, key, name_,
                                hint, fmt::join(keys(), ", ")));
}

void Config::apply_node(const YAML::Node& node, const std::string& prefix,
                        const std::string& source) {
  for (const auto& item : node) {
    const std::string key = prefix + item.first.as<std::string>();
    const YAML::Node& value = item.second;
    const std::string where = where_in(source, item.first);
    Field* field = find(key);
    if (field && field->shorthand && value.IsMap()) {  // the group's own keys
      apply_node(value, key + ".", source);
    } else if (field) {
      if (field->is_map) {
        if (!value.IsMap()) throw ConfigError(fmt::format("{}: {} must be a map", where, key));
        for (const auto& entry : value) {
          if (!entry.second.IsScalar()) {
            throw ConfigError(fmt::format("{}: {}.{} must be a single value", where, key,
                                          entry.first.as<std::string>()));
          }
          (*field->map)[entry.first.as<std::string>()] = entry.second.Scalar();
        }
      } else if (value.IsScalar()) {
        field->assign(value.Scalar(), where);
      } else if (value.IsSequence()) {  // [64, 64] reaches a list field as "64,64"
        std::string joined;
        for (const auto& element : value) {
          if (!element.IsScalar())
            throw ConfigError(fmt::format("{}: {} must be a flat list", where, key));
          joined += (joined.empty() ? "" : ",") + element.Scalar();
        }
        field->assign(joined, where);
      } else {
        throw ConfigError(fmt::format("{}: {} must be a single value", where, key));
      }
    } else if (value.IsMap()) {
      apply_node(value, key + ".", source);
    } else {
      unknown_key(key, where);
    }
  }
}

void Config::load_string(const std::string& yaml, const std::string& source) {
  const YAML::Node root = parse_yaml<ConfigError>(yaml, source);
  if (root.IsNull()) return;
  if (!root.IsMap()) throw ConfigError(source + ": a config file must be a map of keys to values");
  try {
    apply_node(root, "", source);
  } catch (const YAML::Exception& error) {
    throw ConfigError(fmt::format("{}:{}: {}", source, error.mark.line + 1, error.msg));
  }
}

void Config::load_file(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_text_file(path);
  } catch (const std::runtime_error& error) {
    throw ConfigError(error.what());
  }
  load_string(text, path.string());
}

void Config::set(const std::string& assignment) {
  std::string key, value;
  try {
    std::tie(key, value) = split_assignment(assignment, "--set");
  } catch (const std::invalid_argument& error) {
    throw ConfigError(error.what());  // the config's own error, as every other bad --set
  }
  const std::string where = "--set " + assignment;
  if (Field* field = find(key)) {
    if (field->is_map) {
      throw ConfigError(where + ": set one entry of a map as " + key + ".NAME=VALUE");
    }
    field->assign(value, where);
    return;
  }
  // "env_kwargs.is_slippery=true" sets one entry of a map field.
  const auto dot = key.rfind('.');
  if (dot != std::string::npos) {
    if (Field* field = find(key.substr(0, dot)); field && field->is_map) {
      (*field->map)[key.substr(dot + 1)] = value;
      return;
    }
  }
  unknown_key(key, where);
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> names;
  for (const auto& field : fields_) names.push_back(field.key);
  return names;
}

namespace {
// The keys' dotted paths as a tree, so the YAML comes out nested as people write it.
struct YamlTree {
  std::string value;
  const Kwargs* map = nullptr;
  std::vector<std::pair<std::string, YamlTree>> children;  // in binding order

  YamlTree& child(const std::string& name) {
    for (auto& [key, node] : children) {
      if (key == name) return node;
    }
    children.emplace_back(name, YamlTree{});
    return children.back().second;
  }
  void emit(YAML::Emitter& out) const {
    out << YAML::BeginMap;
    for (const auto& [key, node] : children) {
      out << YAML::Key << key << YAML::Value;
      if (node.map) {
        out << YAML::BeginMap;
        for (const auto& [k, v] : *node.map) out << YAML::Key << k << YAML::Value << v;
        out << YAML::EndMap;
      } else if (node.children.empty()) {
        out << node.value;
      } else {
        node.emit(out);
      }
    }
    out << YAML::EndMap;
  }
};
}  // namespace

std::string Config::to_yaml() const {
  YamlTree root;
  for (const auto& field : fields_) {
    if (field.shorthand) continue;
    YamlTree* node = &root;
    for (const auto& part : split_list(field.key, '.')) node = &node->child(part);
    if (field.is_map) {
      node->map = field.map;
    } else {
      node->value = field.show();
    }
  }
  YAML::Emitter out;
  root.emit(out);
  return std::string(out.c_str()) + "\n";
}

std::string Config::describe() const {
  std::string text;
  for (const auto& field : fields_) {
    if (field.shorthand) continue;
    const std::string value = field.is_map ? fmt::format("{}", *field.map) : field.show();
    text += fmt::format("  {:<28} {:<14} {}\n", field.key, value, field.help);
  }
  return text;
}

}  // namespace rl
