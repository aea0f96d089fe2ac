#pragma once
// The env registry: `rl::make("FrozenLake-v1", {{"map_name", "8x8"}})` builds an env
// by its Gymnasium ID, with Gymnasium's keyword names and registered episode limits,
// wrapped in TimeLimit. Every env accepts the keyword `max_episode_steps`, which
// overrides the registered limit.

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/env.hpp"
#include "rl/multi_agent_env.hpp"
#include "rl/parse.hpp"
#include "rl/vector_env.hpp"

namespace rl {

/// One keyword an env accepts.
struct KeywordSpec {
  std::string name;
  std::string default_value;  ///< as text; empty when the default is "unset"
  std::string help;
};

/// What the registry knows about one ID.
struct EnvSpec {
  std::string id;
  std::string summary;
  std::vector<KeywordSpec> keywords;
  Kwargs preset;  ///< keywords this ID fixes (FrozenLake8x8-v1: map_name=8x8)
  std::optional<int> max_episode_steps;  ///< Gymnasium's registered limit
  std::optional<double> reward_threshold;
  /// Builds the unwrapped env from the (checked) keywords.
  std::function<std::unique_ptr<AnyEnv>(const KwargReader&)> build;
  /// Wraps the env in TimeLimit (the factory knows the env's types).
  std::function<std::unique_ptr<AnyEnv>(std::unique_ptr<AnyEnv>, int)> limit;
};

/// What the registry knows about one multi-agent ID.
struct MultiAgentEnvSpec {
  /// The ID, or for a family the pattern its IDs follow (Level-Based Foraging's).
  std::string id;
  std::string summary;
  /// A family's: the keywords an ID of it fixes, or nullopt if the ID is not
  /// one of the family's (empty function: `id` exactly, with `preset`).
  std::function<std::optional<Kwargs>(const std::string& id)> match;
  std::vector<KeywordSpec> keywords;
  Kwargs preset;
  std::optional<int> max_episode_steps;
  std::function<std::unique_ptr<MultiAgentEnv>(const KwargReader&)> build;
};

/// All registered IDs, sorted.
std::vector<std::string> registered_ids();

/// The spec of `id`; throws std::invalid_argument listing the registered IDs if unknown.
const EnvSpec& spec(const std::string& id);

/// Builds `id` with `kwargs`. Unknown IDs, unknown keywords and malformed values are
/// std::invalid_argument errors that say what is valid.
std::unique_ptr<AnyEnv> make(const std::string& id, const Kwargs& kwargs = {});

/// The registered multi-agent IDs, sorted.
std::vector<std::string> registered_multi_agent_ids();
/// Whether `id` names a multi-agent env.
bool is_multi_agent(const std::string& id);
/// The spec of a multi-agent `id` (an ID, or one of a family's); throws
/// std::invalid_argument listing them if unknown.
const MultiAgentEnvSpec& multi_agent_spec(const std::string& id);
/// The keywords `id` fixes (its spec's preset, or what its family's pattern says).
Kwargs multi_agent_preset(const std::string& id);
/// Builds a multi-agent `id` with `kwargs` and its episode limit (the keyword
/// `max_episode_steps` overrides the registered one); errors as make()'s.
std::unique_ptr<MultiAgentEnv> make_multi_agent(const std::string& id, const Kwargs& kwargs = {});

/// As make(), typed: throws std::invalid_argument if the env's observation or
/// action type is not `Obs` / `Act`.
template <class Obs, class Act>
std::unique_ptr<Env<Obs, Act>> make_env(const std::string& id, const Kwargs& kwargs = {}) {
  auto env = make(id, kwargs);
  if (auto* typed = dynamic_cast<Env<Obs, Act>*>(env.get())) {
    env.release();
    return std::unique_ptr<Env<Obs, Act>>(typed);
  }
  throw std::invalid_argument(id + " has observations " + describe(env->observation_space()) +
                              " and actions " + describe(env->action_space()) +
                              ", which this program cannot use");
}

/// As make(), as the env's own class `E` (for what only it offers, such as a
/// trading env's series): throws std::logic_error if `id` builds another one,
/// or wraps it (in a TimeLimit: an ID with a registered limit).
template <class E>
std::unique_ptr<E> make_as(const std::string& id, const Kwargs& kwargs = {}) {
  auto env = make(id, kwargs);
  if (auto* typed = dynamic_cast<E*>(env.get())) {
    env.release();
    return std::unique_ptr<E>(typed);
  }
  throw std::logic_error(id + " does not build the class asked for, unwrapped");
}

/// `num_envs` copies of `id`, each made with `kwargs`, as one vector env.
template <class Act>
VectorEnv<Act> make_vector_env(const std::string& id, const Kwargs& kwargs, int num_envs,
                               AutoReset mode) {
  if (num_envs < 1) throw std::invalid_argument("num_envs must be at least 1");
  std::vector<std::unique_ptr<Env<Eigen::VectorXf, Act>>> envs;
  for (int i = 0; i < num_envs; ++i) envs.push_back(make_env<Eigen::VectorXf, Act>(id, kwargs));
  return VectorEnv<Act>(std::move(envs), mode);
}

}  // namespace rl
