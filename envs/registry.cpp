#include "envs/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <utility>

#include "envs/registry_entries.hpp"

namespace rl {
namespace {

const std::vector<EnvSpec>& all_specs() {
  static const std::vector<EnvSpec> specs = [] {
    std::vector<EnvSpec> list;
    register_frozen_lake(list);
    register_cart_pole(list);
    register_lunar_lander(list);
    register_mountain_car(list);
    register_finance(list);
    register_pendulum(list);
    register_acrobot(list);
    std::sort(list.begin(), list.end(),
              [](const EnvSpec& a, const EnvSpec& b) { return a.id < b.id; });
    return list;
  }();
  return specs;
}

const std::vector<MultiAgentEnvSpec>& all_multi_agent_specs() {
  static const std::vector<MultiAgentEnvSpec> specs = [] {
    std::vector<MultiAgentEnvSpec> list;
    register_multi_agent(list);
    std::sort(list.begin(), list.end(),
              [](const MultiAgentEnvSpec& a, const MultiAgentEnvSpec& b) { return a.id < b.id; });
    return list;
  }();
  return specs;
}

template <class Spec>
std::vector<std::string> keyword_names(const Spec& env) {
  std::vector<std::string> names;
  for (const auto& keyword : env.keywords) names.push_back(keyword.name);
  names.push_back("max_episode_steps");
  return names;
}

}  // namespace

std::vector<std::string> registered_ids() {
  std::vector<std::string> ids;
  for (const auto& s : all_specs()) ids.push_back(s.id);
  return ids;
}

const EnvSpec& spec(const std::string& id) {
  for (const auto& s : all_specs()) {
    if (s.id == id) return s;
  }
  throw std::invalid_argument(fmt::format("unknown environment ID '{}'; registered IDs: {}", id,
                                          fmt::join(registered_ids(), ", ")));
}

namespace {

/// The ID's preset keywords overridden by the caller's (as in gym.make), after
/// checking that each is one the ID knows.
template <class Spec>
Kwargs checked_keywords(const Spec& env_spec, const Kwargs& kwargs) {
  const auto valid = keyword_names(env_spec);
  for (const auto& [key, value] : kwargs) {
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      throw std::invalid_argument(fmt::format("{}: unknown keyword '{}'; valid keywords: {}",
                                              env_spec.id, key, fmt::join(valid, ", ")));
    }
  }
  Kwargs merged = env_spec.preset;
  for (const auto& [key, value] : kwargs) merged[key] = value;
  return merged;
}

/// The episode limit the keywords ask for (the registered one by default).
int episode_limit(const KwargReader& reader, std::optional<int> registered) {
  const int limit = reader.integer("max_episode_steps", registered.value_or(0));
  if (reader.has("max_episode_steps") && limit <= 0) {
    reader.fail("max_episode_steps", "must be a positive number of steps");
  }
  return limit;
}

}  // namespace

std::vector<std::string> registered_multi_agent_ids() {
  std::vector<std::string> ids;
  for (const auto& s : all_multi_agent_specs()) ids.push_back(s.id);
  return ids;
}

namespace {

/// The spec `id` names and the keywords it fixes, if it is a multi-agent one.
std::optional<std::pair<const MultiAgentEnvSpec*, Kwargs>> resolve_multi_agent(
    const std::string& id) {
  for (const auto& s : all_multi_agent_specs()) {
    if (!s.match && s.id == id) return std::make_pair(&s, s.preset);
    if (s.match) {
      if (auto preset = s.match(id)) return std::make_pair(&s, *preset);
    }
  }
  return std::nullopt;
}

}  // namespace

bool is_multi_agent(const std::string& id) { return resolve_multi_agent(id).has_value(); }

const MultiAgentEnvSpec& multi_agent_spec(const std::string& id) {
  if (auto found = resolve_multi_agent(id)) return *found->first;
  throw std::invalid_argument(fmt::format("unknown multi-agent environment ID '{}'; registered: {}",
                                          id, fmt::join(registered_multi_agent_ids(), ", ")));
}

Kwargs multi_agent_preset(const std::string& id) {
  multi_agent_spec(id);  // throws for an unknown ID
  return resolve_multi_agent(id)->second;
}

std::unique_ptr<MultiAgentEnv> make_multi_agent(const std::string& id, const Kwargs& kwargs) {
  const MultiAgentEnvSpec& env_spec = multi_agent_spec(id);
  MultiAgentEnvSpec with_preset = env_spec;
  with_preset.preset = multi_agent_preset(id);
  with_preset.id = id;
  const Kwargs merged = checked_keywords(with_preset, kwargs);
  const KwargReader reader(id, merged);
  auto env = env_spec.build(reader);
  env->set_name(id);
  if (const int limit = episode_limit(reader, env_spec.max_episode_steps); limit > 0) {
    env->set_episode_limit(limit);
  }
  return env;
}

std::unique_ptr<AnyEnv> make(const std::string& id, const Kwargs& kwargs) {
  if (is_multi_agent(id)) {
    throw std::invalid_argument(id + " is a multi-agent env: make it with make_multi_agent()");
  }
  const EnvSpec& env_spec = spec(id);
  const Kwargs merged = checked_keywords(env_spec, kwargs);
  const KwargReader reader(id, merged);

  std::unique_ptr<AnyEnv> env = env_spec.build(reader);
  env->set_name(id);
  const int limit = episode_limit(reader, env_spec.max_episode_steps);
  if (limit > 0) {
    env = env_spec.limit(std::move(env), limit);
    env->set_name(id);
  }
  return env;
}

}  // namespace rl
