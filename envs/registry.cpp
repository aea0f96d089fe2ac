#include "envs/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>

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

std::vector<std::string> keyword_names(const EnvSpec& env) {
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

std::unique_ptr<AnyEnv> make(const std::string& id, const Kwargs& kwargs) {
  const EnvSpec& env_spec = spec(id);
  const auto valid = keyword_names(env_spec);
  for (const auto& [key, value] : kwargs) {
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      throw std::invalid_argument(fmt::format("{}: unknown keyword '{}'; valid keywords: {}", id,
                                              key, fmt::join(valid, ", ")));
    }
  }
  // The caller's keywords override the ones the ID presets, as in gym.make.
  Kwargs merged = env_spec.preset;
  for (const auto& [key, value] : kwargs) merged[key] = value;
  const KwargReader reader(id, merged);

  std::unique_ptr<AnyEnv> env = env_spec.build(reader);
  env->set_name(id);
  const int limit = reader.integer("max_episode_steps", env_spec.max_episode_steps.value_or(0));
  if (reader.has("max_episode_steps") && limit <= 0) {
    reader.fail("max_episode_steps", "must be a positive number of steps");
  }
  if (limit > 0) {
    env = env_spec.limit(std::move(env), limit);
    env->set_name(id);
  }
  return env;
}

}  // namespace rl
