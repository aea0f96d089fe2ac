// rl_env: the environment inspector, the scripted interface of every registered env.
//
//   rl_env list
//   rl_env info ID [--kw k=v]...
//   rl_env check ID [--kw k=v]... [--seed N]
//   rl_env bench ID [--kw k=v]... [--steps N] [--seed N]
//   rl_env reset ID [--kw k=v]... --seed N [--times T]
//   rl_env replay ID [--kw k=v]... [--seed N] [--state v1,v2,...] --actions a1,a2,...
//   rl_env model ID [--kw k=v]...
//   rl_env render ID [--kw k=v]... [--seed N] [--state v1,...] [--actions a1,...] --out F.png
//   [--sheet]
//
// Output is JSON (one object, or one per line for replay), except for list and
// check, which print lines for people. Exit status 0 on success, 1 with a one-line
// reason on stderr otherwise. Multi-agent IDs (CoopGoal-v0, Level-Based
// Foraging) take joint actions written a:b per step, one action per agent, and
// print `obs` and `rewards` as a list per agent. render writes the env's frame
// (Gymnasium's rgb_array) after the actions as a PNG file, or with --sheet
// every step's frame on one sheet; to .mp4 or .gif, every frame as a video at
// the env's frames a second.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/common/app.hpp"
#include "envs/registry.hpp"
#include "rl/env_checker.hpp"
#include "rl/multi_agent_env_checker.hpp"
#include "rl/random.hpp"
#include "rl/render/canvas.hpp"
#include "rl/render/episode_film.hpp"
#include "rl/render/video_writer.hpp"

namespace {

using nlohmann::json;

// Floats printed with their shortest exact decimal form, not as widened doubles.
json float_list(const Eigen::VectorXf& values) {
  json out = json::array();
  for (float v : std::vector<float>(values.data(), values.data() + values.size())) {
    out.push_back(std::isfinite(v) ? json(std::stod(fmt::format("{}", v))) : json(nullptr));
  }
  return out;
}

/// --state v1,v2,...: the numbers.
std::vector<double> parse_state(const std::string& text) {
  std::vector<double> state;
  for (const auto& part : rl::split_list(text)) {
    auto value = rl::parse_double(part);
    if (!value) throw std::invalid_argument("--state: '" + part + "' is not a number");
    state.push_back(*value);
  }
  return state;
}

json keywords_json(const std::vector<rl::KeywordSpec>& specs) {
  json keywords = json::array();
  for (const auto& k : specs) {
    keywords.push_back({{"name", k.name}, {"default", k.default_value}, {"help", k.help}});
  }
  return keywords;
}

/// A line per check for people, then the verdict; the exit status.
int print_checks(const std::string& id, const std::vector<rl::CheckResult>& results) {
  for (const auto& r : results) {
    std::cout << fmt::format("{:<5} {:<38} {}\n", rl::to_string(r.status), r.name, r.detail);
  }
  const bool passed = rl::all_passed(results);
  std::cout << (passed ? id + ": all checks passed\n" : id + ": some checks failed\n");
  return passed ? 0 : 1;
}

int run_list() {
  for (const auto& id : rl::registered_ids()) std::cout << id << '\n';
  for (const auto& id : rl::registered_multi_agent_ids()) std::cout << id << "  (multi-agent)\n";
  return 0;
}

// --- multi-agent envs -----------------------------------------------------------

json observation_lists(const rl::MultiAgentEnv& env) {
  json out = json::array();
  for (Eigen::Index i = 0; i < env.observations().rows(); ++i) {
    out.push_back(float_list(env.observations().row(i).transpose()));
  }
  return out;
}

int run_multi_agent_info(const std::string& id, const rl::Kwargs& kwargs) {
  const auto& spec = rl::multi_agent_spec(id);
  auto env = rl::make_multi_agent(id, kwargs);
  json keywords = keywords_json(spec.keywords);
  json info{
      {"id", id},
      {"summary", spec.summary},
      {"agents", env->num_agents()},
      {"observation_space", rl::to_json(rl::Space(env->observation_space()))},
      {"action_space", rl::to_json(rl::Space(env->action_space()))},
      {"state_space", rl::to_json(rl::Space(env->state_space()))},
      {"max_episode_steps", env->episode_limit() ? json(*env->episode_limit()) : json(nullptr)},
      {"preset", rl::multi_agent_preset(id)},
      {"kwargs", kwargs},
      {"keywords", keywords}};
  std::cout << info.dump(2) << '\n';
  return 0;
}

int run_multi_agent_check(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed) {
  const auto results =
      rl::check_multi_agent_env([&] { return rl::make_multi_agent(id, kwargs); }, seed);
  return print_checks(id, results);
}

int run_multi_agent_bench(const std::string& id, const rl::Kwargs& kwargs, long steps,
                          std::uint64_t seed) {
  if (steps <= 0) throw std::invalid_argument("--steps must be positive");
  auto env = rl::make_multi_agent(id, kwargs);
  rl::Rng rng(seed);
  std::vector<int> actions(static_cast<std::size_t>(env->num_agents()));
  const auto start = std::chrono::steady_clock::now();
  long episodes = 0;
  env->reset(rng());
  for (long i = 0; i < steps; ++i) {
    for (auto& a : actions) a = env->action_space().sample(rng);
    if (env->step(actions).done()) env->reset(), ++episodes;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json result{
      {"id", id},           {"kwargs", kwargs},
      {"steps", steps},     {"episodes", episodes},
      {"seconds", seconds}, {"steps_per_s", steps / seconds},
      {"threads", 1},       {"note", "random joint actions (sampling included), one thread"}};
  std::cout << result.dump(2) << '\n';
  return 0;
}

int run_multi_agent_reset(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed,
                          int times) {
  if (times < 1) throw std::invalid_argument("--times must be at least 1");
  auto env = rl::make_multi_agent(id, kwargs);
  for (int i = 0; i < times; ++i) {
    env->reset(i == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt);
    std::cout << json{{"obs", observation_lists(*env)}}.dump() << '\n';
  }
  return 0;
}

std::vector<int> parse_joint_action(const std::string& text) {
  std::vector<int> joint;
  for (const auto& part : rl::split_list(text, ':')) {
    auto value = rl::parse_double(part);
    if (!value || !std::isfinite(*value) || std::abs(*value) > 1e9 ||
        *value != static_cast<int>(*value)) {
      throw std::invalid_argument("--actions: '" + text + "' is not a joint action a:b:...");
    }
    joint.push_back(static_cast<int>(*value));
  }
  return joint;
}

int run_multi_agent_replay(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed,
                           const std::string& state_text, const std::string& actions_text) {
  auto env = rl::make_multi_agent(id, kwargs);
  env->reset(seed);
  if (!state_text.empty()) env->set_state(parse_state(state_text));
  for (const auto& text : rl::split_list(actions_text)) {
    const auto status = env->step(parse_joint_action(text));
    json rewards = json::array();
    for (Eigen::Index i = 0; i < env->rewards().size(); ++i) rewards.push_back(env->rewards()[i]);
    json line{{"obs", observation_lists(*env)},
              {"rewards", rewards},
              {"terminated", status.terminated},
              {"truncated", status.truncated}};
    std::cout << line.dump() << '\n';
    if (status.done()) break;
  }
  return 0;
}

int run_info(const std::string& id, const rl::Kwargs& kwargs) {
  const auto& spec = rl::spec(id);
  auto env = rl::make(id, kwargs);
  json keywords = keywords_json(spec.keywords);
  keywords.push_back(
      {{"name", "max_episode_steps"},
       {"default", spec.max_episode_steps ? std::to_string(*spec.max_episode_steps) : ""},
       {"help", "episode limit (TimeLimit); overrides the registered one"}});
  json info{
      {"id", id},
      {"summary", spec.summary},
      {"observation_space", rl::to_json(env->observation_space())},
      {"action_space", rl::to_json(env->action_space())},
      {"max_episode_steps",
       env->max_episode_steps() ? json(*env->max_episode_steps()) : json(nullptr)},
      {"reward_threshold", spec.reward_threshold ? json(*spec.reward_threshold) : json(nullptr)},
      {"has_model", env->model() != nullptr},
      {"kwargs", kwargs},
      {"keywords", keywords}};
  std::cout << info.dump(2) << '\n';
  return 0;
}

int run_check(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed) {
  const auto results = rl::check_env([&] { return rl::make(id, kwargs); }, seed);
  return print_checks(id, results);
}

// Steps through the typed, allocation-free interface (the flat one allocates).
template <class Obs, class Act>
long run_steps(rl::Env<Obs, Act>& env, long steps, rl::Rng& rng) {
  long episodes = 0;
  const auto& actions = env.action_space();
  Obs observation = env.blank_observation();
  env.reset(rng(), observation);
  for (long i = 0; i < steps; ++i) {
    Act action;
    if constexpr (std::is_same_v<Act, int>) {
      action = std::get<rl::Discrete>(actions).sample(rng);
    } else if constexpr (std::is_same_v<Act, Eigen::VectorXi>) {
      action = std::get<rl::MultiDiscrete>(actions).sample(rng);
    } else {
      action = std::get<rl::Box>(actions).sample(rng);
    }
    if (env.step(action, observation).done()) env.reset(std::nullopt, observation), ++episodes;
  }
  return episodes;
}

int run_bench(const std::string& id, const rl::Kwargs& kwargs, long steps, std::uint64_t seed) {
  if (steps <= 0) throw std::invalid_argument("--steps must be positive");
  auto env = rl::make(id, kwargs);
  rl::Rng rng(seed);
  const auto start = std::chrono::steady_clock::now();
  long episodes;
  if (auto* discrete = dynamic_cast<rl::Env<int, int>*>(env.get())) {
    episodes = run_steps(*discrete, steps, rng);
  } else if (auto* boxed = dynamic_cast<rl::Env<Eigen::VectorXf, int>*>(env.get())) {
    episodes = run_steps(*boxed, steps, rng);
  } else if (auto* continuous =
                 dynamic_cast<rl::Env<Eigen::VectorXf, Eigen::VectorXf>*>(env.get())) {
    episodes = run_steps(*continuous, steps, rng);
  } else if (auto* multi = dynamic_cast<rl::Env<Eigen::VectorXf, Eigen::VectorXi>*>(env.get())) {
    episodes = run_steps(*multi, steps, rng);
  } else {
    throw std::invalid_argument(id + ": bench does not know this env's types");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json result{{"id", id},           {"kwargs", kwargs},
              {"steps", steps},     {"episodes", episodes},
              {"seconds", seconds}, {"steps_per_s", steps / seconds},
              {"threads", 1},       {"note", "random actions (sampling included), one thread"}};
  std::cout << result.dump(2) << '\n';
  return 0;
}

Eigen::VectorXf parse_action(const std::string& text, const rl::Space& space) {
  std::vector<float> values;
  for (const auto& part : rl::split_list(text, ':')) {
    auto value = rl::parse_double(part);
    if (!value) throw std::invalid_argument("--actions: '" + text + "' is not a number");
    values.push_back(static_cast<float>(*value));
  }
  if (std::holds_alternative<rl::Discrete>(space) && values.size() != 1) {
    throw std::invalid_argument("--actions: a discrete action is one integer, got '" + text + "'");
  }
  return Eigen::Map<Eigen::VectorXf>(values.data(), static_cast<Eigen::Index>(values.size()));
}

int run_replay(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed,
               const std::string& state_text, const std::string& actions_text) {
  auto env = rl::make(id, kwargs);
  env->reset_flat(seed);
  if (!state_text.empty()) env->set_state(parse_state(state_text));
  for (const auto& text : rl::split_list(actions_text)) {
    const auto step = env->step_flat(parse_action(text, env->action_space()));
    json line{{"obs", float_list(step.observation)},
              {"reward", step.reward},
              {"terminated", step.terminated},
              {"truncated", step.truncated}};
    std::cout << line.dump() << '\n';
    if (step.done()) break;
  }
  return 0;
}

// The first reset with the seed, the next times - 1 without one: a line each,
// so that the env's stream continuing (as Gymnasium's does) is visible.
int run_reset(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed, int times) {
  if (times < 1) throw std::invalid_argument("--times must be at least 1");
  auto env = rl::make(id, kwargs);
  for (int i = 0; i < times; ++i) {
    const auto first = env->reset_flat(i == 0 ? std::optional<std::uint64_t>(seed) : std::nullopt);
    std::cout << json{{"obs", float_list(first)}}.dump() << '\n';
  }
  return 0;
}

/// What `rl_env render` draws: after the reset (and --state), then after
/// each action until the episode ends.
struct RenderRequest {
  std::string state, actions;
  std::filesystem::path out;
  bool sheet = false;

  bool video() const { return rl::VideoWriter::writes(out); }
  void check() const {
    if (out.extension() != ".png" && !video()) {
      throw std::invalid_argument("--out: '" + out.string() + "' must end in .png, .mp4 or .gif");
    }
  }
  /// A video of every frame at `fps`; else the last frame, or with --sheet
  /// every frame on a sheet titled `title`.
  void write(const rl::EpisodeFilm& film, rl::RgbFrame last, const std::string& title,
             int fps) const {
    if (video()) {
      rl::VideoWriter writer(out, fps);
      for (const rl::RgbFrame& frame : film.frames()) writer.add(frame);
      writer.finish();
    } else if (sheet) {
      film.write_sheet(out, title);
    } else {
      rl::write_png(out, last);
    }
  }
};

std::string step_caption(int step, double reward) {
  return reward == 0 ? fmt::format("step {}", step) : fmt::format("step {}: {:+.2f}", step, reward);
}

/// One action played: the reward it paid (the team's, for many agents) and
/// whether the episode ended.
struct Played {
  double reward;
  bool done;
};

/// Draws with `render` after the reset and after each of request.actions,
/// played by `play`, and writes the picture.
int render_actions(const std::string& title, int fps, const RenderRequest& request,
                   const std::function<rl::RgbFrame()>& render,
                   const std::function<Played(const std::string&)>& play) {
  rl::EpisodeFilm film;
  const bool every_frame = request.sheet || request.video();
  rl::RgbFrame frame = render();
  if (every_frame) film.add(frame, "start");
  int steps = 0;
  const auto actions =
      request.actions.empty() ? std::vector<std::string>{} : rl::split_list(request.actions);
  for (const auto& text : actions) {
    const Played played = play(text);
    frame = render();
    if (every_frame) film.add(frame, step_caption(++steps, played.reward));
    if (played.done) break;
  }
  request.write(film, std::move(frame), title, fps);
  return 0;
}

int run_render(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed,
               const RenderRequest& request) {
  request.check();
  auto env = rl::make(id, kwargs);
  env->reset_flat(seed);
  if (!request.state.empty()) env->set_state(parse_state(request.state));
  return render_actions(
      fmt::format("{}, seed {}", id, seed), env->render_fps(), request,
      [&] { return env->render(); },
      [&](const std::string& text) {
        const auto step = env->step_flat(parse_action(text, env->action_space()));
        return Played{step.reward, step.done()};
      });
}

int run_multi_agent_render(const std::string& id, const rl::Kwargs& kwargs, std::uint64_t seed,
                           const RenderRequest& request) {
  request.check();
  auto env = rl::make_multi_agent(id, kwargs);
  env->reset(seed);
  if (!request.state.empty()) env->set_state(parse_state(request.state));
  return render_actions(
      fmt::format("{}, seed {}", id, seed), env->render_fps(), request,
      [&] { return env->render(); },
      [&](const std::string& text) {
        const auto status = env->step(parse_joint_action(text));
        return Played{env->rewards().sum(), status.done()};
      });
}

int run_model(const std::string& id, const rl::Kwargs& kwargs) {
  auto env = rl::make(id, kwargs);
  const rl::TabularModel* model = env->model();
  if (!model) throw std::invalid_argument(id + " has no known transition model");
  json table = json::object();
  for (int s = 0; s < model->num_states; ++s) {
    json actions = json::object();
    for (int a = 0; a < model->num_actions; ++a) {
      json outcomes = json::array();
      for (const auto& o : model->outcomes(s, a)) {
        outcomes.push_back({o.probability, o.next_state, o.reward, o.terminated});
      }
      actions[std::to_string(a)] = outcomes;
    }
    table[std::to_string(s)] = actions;
  }
  std::cout << table.dump() << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rl_env: inspect, check, benchmark and replay registered environments"};
  app.require_subcommand(1);
  std::string id;
  std::vector<std::string> kw;
  std::uint64_t seed = 0;
  long steps = 1000000;
  std::string state, actions;
  int times = 1;

  auto with_env = [&](CLI::App* command) {
    command->add_option("id", id, "environment ID (see rl_env list)")->required();
    command->add_option("--kw", kw, "env keyword key=value (repeatable)");
    return command;
  };
  auto* list = app.add_subcommand("list", "registered IDs");
  auto* info = with_env(app.add_subcommand("info", "spaces, episode limit and keywords, as JSON"));
  auto* check = with_env(app.add_subcommand("check", "check the env contract"));
  check->add_option("--seed", seed, "seed of the trajectories played");
  auto* bench = with_env(app.add_subcommand("bench", "raw steps/s with random actions"));
  bench->add_option("--steps", steps, "steps to time");
  bench->add_option("--seed", seed, "seed of the env and the actions");
  auto* reset =
      with_env(app.add_subcommand("reset", "first observations, as JSON: seeded, then not"));
  reset->add_option("--seed", seed, "the first reset's seed")->required();
  reset->add_option("--times", times, "resets: the first with the seed, the rest without");
  auto* replay = with_env(app.add_subcommand("replay", "apply actions, print each step as JSON"));
  replay->add_option("--seed", seed, "reset seed");
  replay->add_option("--state", state, "physical state to set after reset: v1,v2,...");
  replay->add_option("--actions", actions, "actions a1,a2,... (vector actions as x:y)")->required();
  auto* model = with_env(app.add_subcommand("model", "the transition table as JSON"));
  RenderRequest picture;
  auto* render = with_env(app.add_subcommand("render", "the env's frame as a PNG file"));
  render->add_option("--seed", seed, "reset seed");
  render->add_option("--state", picture.state, "physical state to set after reset: v1,v2,...");
  render->add_option("--actions", picture.actions, "actions to play first: a1,a2,...");
  render->add_option("--out", picture.out, "the file: .png (a frame or --sheet), .mp4 or .gif")
      ->required();
  render->add_flag("--sheet", picture.sheet, "every step's frame on one sheet, not the last only");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  try {
    const rl::Kwargs kwargs = rl::app::parse_kwargs(kw);
    if (*list) return run_list();
    if (rl::is_multi_agent(id)) {
      if (*info) return run_multi_agent_info(id, kwargs);
      if (*check) return run_multi_agent_check(id, kwargs, seed);
      if (*bench) return run_multi_agent_bench(id, kwargs, steps, seed);
      if (*reset) return run_multi_agent_reset(id, kwargs, seed, times);
      if (*replay) return run_multi_agent_replay(id, kwargs, seed, state, actions);
      if (*render) return run_multi_agent_render(id, kwargs, seed, picture);
      throw std::invalid_argument(id + " is a multi-agent env: it has no transition model");
    }
    if (*info) return run_info(id, kwargs);
    if (*check) return run_check(id, kwargs, seed);
    if (*bench) return run_bench(id, kwargs, steps, seed);
    if (*reset) return run_reset(id, kwargs, seed, times);
    if (*replay) return run_replay(id, kwargs, seed, state, actions);
    if (*model) return run_model(id, kwargs);
    if (*render) return run_render(id, kwargs, seed, picture);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rl_env: %s\n", error.what());
    return 1;
  }
  return 1;
}
