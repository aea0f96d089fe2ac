#include "rl/env_checker.hpp"

#include <fmt/format.h>

#include <cmath>
#include <variant>

namespace rl {
namespace {

using Status = CheckResult::Status;

// True if every element of `flat` is an integer small enough for an int.
bool integral(const Eigen::VectorXf& flat) {
  for (Eigen::Index i = 0; i < flat.size(); ++i) {
    if (!(flat[i] == std::round(flat[i]) && std::abs(flat[i]) < 1e9f)) return false;
  }
  return true;
}

bool in_space(const Space& space, const Eigen::VectorXf& flat) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) {
    return flat.size() == 1 && integral(flat) && discrete->contains(static_cast<int>(flat[0]));
  }
  if (const auto* multi = std::get_if<MultiDiscrete>(&space)) {
    return integral(flat) && multi->contains(flat.cast<int>());
  }
  return std::get<Box>(space).contains(flat);
}

Eigen::VectorXf sample_flat(const Space& space, Rng& rng) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) {
    return Eigen::VectorXf::Constant(1, static_cast<float>(discrete->sample(rng)));
  }
  if (const auto* multi = std::get_if<MultiDiscrete>(&space)) {
    return multi->sample(rng).cast<float>();
  }
  return std::get<Box>(space).sample(rng);
}

// An action just outside `space`: one past the range, or one element too many.
Eigen::VectorXf invalid_action(const Space& space) {
  if (const auto* discrete = std::get_if<Discrete>(&space)) {
    return Eigen::VectorXf::Constant(1, static_cast<float>(discrete->start + discrete->n));
  }
  if (const auto* multi = std::get_if<MultiDiscrete>(&space)) {
    Eigen::VectorXf bad = multi->start.cast<float>();
    bad[0] = static_cast<float>(multi->start[0] + multi->nvec[0]);
    return bad;
  }
  return Eigen::VectorXf::Zero(std::get<Box>(space).size() + 1);
}

struct Trajectory {
  std::vector<Eigen::VectorXf> observations;
  std::vector<double> rewards;
  std::vector<bool> ends;
  bool operator==(const Trajectory& other) const {
    return observations == other.observations && rewards == other.rewards && ends == other.ends;
  }
};

// Resets with `seed` and plays `steps` actions drawn from `action_seed`, resetting
// (without a seed) whenever an episode ends.
Trajectory play(AnyEnv& env, std::uint64_t seed, std::uint64_t action_seed, int steps) {
  Rng rng(action_seed);
  Trajectory t;
  t.observations.push_back(env.reset_flat(seed));
  for (int i = 0; i < steps; ++i) {
    auto step = env.step_flat(sample_flat(env.action_space(), rng));
    t.observations.push_back(step.observation);
    t.rewards.push_back(step.reward);
    t.ends.push_back(step.done());
    if (step.done()) t.observations.push_back(env.reset_flat(std::nullopt));
  }
  return t;
}

}  // namespace

const char* to_string(Status status) {
  switch (status) {
    case Status::kPass:
      return "ok";
    case Status::kWarn:
      return "warn";
    case Status::kFail:
      return "FAIL";
  }
  return "?";
}

bool all_passed(const std::vector<CheckResult>& results) {
  for (const auto& r : results) {
    if (r.status == Status::kFail) return false;
  }
  return true;
}

std::vector<CheckResult> check_env(const std::function<std::unique_ptr<AnyEnv>()>& make_env,
                                   std::uint64_t seed) {
  std::vector<CheckResult> results;
  auto report = [&](std::string name, bool ok, std::string detail, Status failure = Status::kFail) {
    results.push_back({std::move(name), ok ? Status::kPass : failure, std::move(detail)});
  };
  // A check that throws unexpectedly fails with the exception's message.
  auto guarded = [&](const std::string& name, const std::function<void()>& check) {
    try {
      check();
    } catch (const std::exception& error) {
      report(name, false, std::string("threw: ") + error.what());
    }
  };
  constexpr int kSteps = 300;

  guarded("step before reset is an error", [&] {
    auto env = make_env();
    Rng rng(seed);
    try {
      env->step_flat(sample_flat(env->action_space(), rng));
      report("step before reset is an error", false, "step() before reset() did not throw");
    } catch (const ResetNeeded&) {
      report("step before reset is an error", true, "throws ResetNeeded");
    }
  });

  guarded("observations and rewards are valid", [&] {
    auto env = make_env();
    Rng rng(seed);
    const auto first = env->reset_flat(seed);
    std::string problem;
    if (!in_space(env->observation_space(), first))
      problem = "the reset observation is outside the space";
    for (int i = 0; i < kSteps && problem.empty(); ++i) {
      auto step = env->step_flat(sample_flat(env->action_space(), rng));
      if (!in_space(env->observation_space(), step.observation)) {
        problem = fmt::format("step {} returned an observation outside {}", i,
                              describe(env->observation_space()));
      } else if (!std::isfinite(step.reward)) {
        problem = fmt::format("step {} returned a non-finite reward", i);
      }
      if (step.done()) env->reset_flat(std::nullopt);
    }
    report("observations and rewards are valid", problem.empty(),
           problem.empty() ? fmt::format("{} random steps inside {}", kSteps,
                                         describe(env->observation_space()))
                           : problem);
  });

  guarded("same seed, same trajectory", [&] {
    auto a = make_env();
    auto b = make_env();
    const bool same = play(*a, seed, seed + 1, kSteps) == play(*b, seed, seed + 1, kSteps);
    report("same seed, same trajectory", same,
           same ? fmt::format("{} steps identical on two envs", kSteps)
                : "two envs reset with the same seed diverged");
  });

  guarded("different seeds differ", [&] {
    auto env = make_env();
    const Trajectory reference = play(*env, seed, seed + 1, kSteps);
    bool differs = false;
    for (std::uint64_t other = 1; other <= 20 && !differs; ++other) {
      differs = !(play(*env, seed + 1000 * other, seed + 1, kSteps) == reference);
    }
    report("different seeds differ", differs,
           differs ? "reset seeds change the trajectory"
                   : "20 other seeds gave the same trajectory: the env looks deterministic",
           Status::kWarn);
  });

  guarded("step after the end is an error", [&] {
    auto env = make_env();
    Rng rng(seed);
    env->reset_flat(seed);
    constexpr int kMaxSteps = 1000000;
    int steps = 0;
    while (steps < kMaxSteps && !env->step_flat(sample_flat(env->action_space(), rng)).done())
      ++steps;
    if (steps == kMaxSteps) {
      report("step after the end is an error", false,
             fmt::format("no episode ended within {} random steps", kMaxSteps), Status::kWarn);
      return;
    }
    try {
      env->step_flat(sample_flat(env->action_space(), rng));
      report("step after the end is an error", false,
             "step() after the episode ended did not throw");
    } catch (const ResetNeeded&) {
      report("step after the end is an error", true,
             fmt::format("throws ResetNeeded (episode ended after {} steps)", steps + 1));
    }
  });

  guarded("invalid actions are rejected", [&] {
    auto env = make_env();
    env->reset_flat(seed);
    const Eigen::VectorXf bad = invalid_action(env->action_space());
    try {
      env->step_flat(bad);
      report("invalid actions are rejected", false, "an action outside the space was accepted");
    } catch (const std::invalid_argument& error) {
      report("invalid actions are rejected", true, error.what());
    }
  });

  guarded("state round-trips", [&] {
    auto env = make_env();
    env->reset_flat(seed);
    try {
      const std::vector<double> state = env->state();
      env->set_state(state);
      report("state round-trips", env->state() == state,
             fmt::format("set_state(state()) keeps all {} values", state.size()));
    } catch (const NotSupported& missing) {
      report("state round-trips", false, missing.what(), Status::kWarn);
    }
  });

  return results;
}

}  // namespace rl
