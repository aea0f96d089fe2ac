#include "rl/multi_agent_env_checker.hpp"

#include <fmt/format.h>

#include <sstream>

#include "rl/random.hpp"

namespace rl {
namespace {

using Status = CheckResult::Status;

/// Random joint actions, valid ones where the env masks actions.
std::vector<int> random_actions(const MultiAgentEnv& env, Rng& rng) {
  const auto masks = env.action_masks();
  std::vector<int> actions(static_cast<std::size_t>(env.num_agents()));
  for (int i = 0; i < env.num_agents(); ++i) {
    std::vector<int> valid;
    for (int a = 0; a < env.action_space().n; ++a) {
      if (masks(i, a)) valid.push_back(a);
    }
    actions[static_cast<std::size_t>(i)] =
        valid.empty()
            ? 0
            : valid[static_cast<std::size_t>(uniform_int(rng, static_cast<int>(valid.size())))];
  }
  return actions;
}

bool inside(const Box& box, const MultiAgentEnv::Observations& observations) {
  for (Eigen::Index i = 0; i < observations.rows(); ++i) {
    if (!box.contains(observations.row(i).transpose())) return false;
  }
  return true;
}

/// A trajectory: every observation and reward, flattened, and its length.
struct Played {
  std::vector<float> values;
  int steps = 0;
  bool ended = false;
};

Played play(MultiAgentEnv& env, std::uint64_t seed, int max_steps, std::uint64_t action_seed) {
  Played played;
  Rng rng(action_seed);
  const auto record = [&] {
    const auto& obs = env.observations();
    played.values.insert(played.values.end(), obs.data(), obs.data() + obs.size());
    for (Eigen::Index i = 0; i < env.rewards().size(); ++i) {
      played.values.push_back(static_cast<float>(env.rewards()[i]));
    }
  };
  env.reset(seed);
  record();
  for (; played.steps < max_steps; ++played.steps) {
    const auto status = env.step(random_actions(env, rng));
    record();
    if (status.done()) {
      played.ended = true;
      ++played.steps;
      break;
    }
  }
  return played;
}

}  // namespace

std::vector<CheckResult> check_multi_agent_env(
    const std::function<std::unique_ptr<MultiAgentEnv>()>& make_env, std::uint64_t seed) {
  std::vector<CheckResult> results;
  const auto add = [&](std::string name, bool ok, std::string detail,
                       Status failure = Status::kFail) {
    results.push_back({std::move(name), ok ? Status::kPass : failure, std::move(detail)});
  };
  auto env = make_env();
  const int limit = env->episode_limit().value_or(1000);

  env->reset(seed);
  add("reset observations in the space", inside(env->observation_space(), env->observations()),
      fmt::format("{} agents, observations of {}", env->num_agents(),
                  env->observation_space().size()));
  add("global state in its space", env->state_space().contains(env->global_state()),
      fmt::format("state of {}", env->state_space().size()));
  const auto masks = env->action_masks();
  add("action masks are agents x actions",
      masks.rows() == env->num_agents() && masks.cols() == env->action_space().n, "");

  bool all_inside = true, states_inside = true;
  Rng rng(seed + 1);
  env->reset(seed);
  int episodes = 0;
  for (int step = 0; step < 2000; ++step) {
    const auto status = env->step(random_actions(*env, rng));
    all_inside = all_inside && inside(env->observation_space(), env->observations());
    states_inside = states_inside && env->state_space().contains(env->global_state());
    if (status.done()) env->reset(), ++episodes;
  }
  add("step observations in the space", all_inside, "2,000 random joint steps");
  add("step global states in the space", states_inside, "");
  add("episodes end", episodes > 0, fmt::format("{} episodes in 2,000 steps", episodes),
      Status::kWarn);

  const auto a = play(*make_env(), seed, limit, seed + 2);
  const auto b = play(*make_env(), seed, limit, seed + 2);
  add("same seed, same episode", a.values == b.values,
      fmt::format("{} steps played twice on fresh envs", a.steps));

  {
    auto ended = make_env();
    const auto played = play(*ended, seed, limit, seed + 3);
    bool refused = false;
    if (played.ended) {
      try {
        ended->step(std::vector<int>(static_cast<std::size_t>(ended->num_agents()), 0));
      } catch (const ResetNeeded&) {
        refused = true;
      }
    }
    add("step after the end is refused", !played.ended || refused,
        played.ended ? "ResetNeeded" : "no episode ended within the limit");
  }
  {
    auto fresh = make_env();
    bool refused = false;
    try {
      fresh->step(std::vector<int>(static_cast<std::size_t>(fresh->num_agents()), 0));
    } catch (const ResetNeeded&) {
      refused = true;
    }
    add("step before reset is refused", refused, "ResetNeeded");
    fresh->reset(seed);
    bool bad_action = false;
    try {
      fresh->step(
          std::vector<int>(static_cast<std::size_t>(fresh->num_agents()), fresh->action_space().n));
    } catch (const std::invalid_argument&) {
      bad_action = true;
    }
    add("an action outside the space is refused", bad_action, "std::invalid_argument");
  }
  {
    // save() mid-episode, load() into a fresh env: both continue the same way.
    auto first = make_env(), second = make_env();
    Rng actions(seed + 4);
    first->reset(seed);
    for (int i = 0; i < 3 && !first->needs_reset(); ++i)
      first->step(random_actions(*first, actions));
    bool same = true;
    std::string detail = "saved after 3 steps, 20 more compared";
    try {
      std::stringstream saved;
      first->save(saved);
      second->load(saved);
      for (int i = 0; i < 20 && !first->needs_reset(); ++i) {
        const auto joint = random_actions(*first, actions);
        const auto s1 = first->step(joint);
        const auto s2 = second->step(joint);
        same = same && s1.terminated == s2.terminated && s1.truncated == s2.truncated &&
               first->observations() == second->observations() &&
               first->rewards() == second->rewards();
      }
    } catch (const NotSupported& error) {
      same = false;
      detail = error.what();
    }
    add("save and load continue exactly", same, detail, Status::kWarn);
  }
  return results;
}

}  // namespace rl
