// windy_mountain_car: exercise 4, the workshop's custom Mountain Car with wind,
// and MountainCar-v0 itself, solved by linear Sarsa(lambda) on tile codes
// (algo: tile_sarsa) or by PPO (algo: ppo), on the training run
// (rl/training_run.hpp).
//
// One run trains on the chosen env and wind (--env, --kw wind_strength=...),
// keeps the best policy of periodic greedy checks (check.*), then scores three
// policies over the same evaluation episodes: the learned one (from its saved
// file), uniformly random actions, and the classic heuristic (push in the
// direction of motion). It says in plain words what it found and writes
// config.yaml, progress.csv, tensorboard/, returns.png, policy.png (the greedy
// action over position x velocity, with a trajectory), trajectory.png (that
// trajectory in phase space), policy.txt (tile_sarsa's tiling and weights) or
// policy.pt (PPO's TorchScript policy) and summary.json (success_rate of each
// policy).
//
// --sweep trains and scores at every wind strength of `sweep_strengths`, each
// in a folder of its own (wind_<strength>/), and plots the three success rates
// (sweep.png) and steps to the goal (sweep_steps.png) against the strength;
// sweep.csv and summary.json list them.

#include "apps/windy_mountain_car/run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "agents/linear/tile_sarsa.hpp"
#include "agents/policy_gradient/ppo.hpp"
#include "agents/torch_runtime.hpp"
#include "agents/training/tile_sarsa_trainee.hpp"
#include "agents/training/trainees.hpp"
#include "apps/windy_mountain_car/policy_score.hpp"
#include "apps/windy_mountain_car/ppo_learner.hpp"
#include "apps/windy_mountain_car/run_config.hpp"
#include "apps/windy_mountain_car/scored_trainee.hpp"
#include "envs/classic_control/mountain_car.hpp"
#include "envs/classic_control/windy_mountain_car.hpp"
#include "envs/registry.hpp"
#include "rl/csv_log.hpp"
#include "rl/diagnostics.hpp"
#include "rl/files.hpp"
#include "rl/plot.hpp"
#include "rl/torch_files.hpp"

namespace rl::app::windy_mountain_car {
namespace {

using CarEnv = Env<Eigen::VectorXf, int>;

/// The tiled box: the config's, or the observation Box with an observed
/// (unbounded) wind tiled over three of its standard deviations.
TileSarsaConfig with_tiling_bounds(TileSarsaConfig agent, const CarEnv& env) {
  const Box& box = std::get<Box>(env.observation_space());
  if (!agent.low.empty() || box.low.allFinite()) return agent;
  double spread = 1.0;
  if (const auto* windy = dynamic_cast<const WindyMountainCar*>(&env.unwrapped())) {
    spread = 3 * std::max(windy->params().wind_strength, 1e-3);
  }
  for (int i = 0; i < box.size(); ++i) {
    agent.low.push_back(std::isfinite(box.low[i]) ? box.low[i] : -spread);
    agent.high.push_back(std::isfinite(box.high[i]) ? box.high[i] : spread);
  }
  return agent;
}

std::string setting(const WindyRunConfig& config, const Kwargs& kwargs) {
  std::string text = config.env;
  for (const auto& [key, value] : kwargs) text += fmt::format(" {}={}", key, value);
  return text;
}

/// What one trained policy left: its run's summary, its scores against the
/// baselines, and its greedy action.
struct Trained {
  nlohmann::json summary;
  Scores scores;
  std::function<int(const Eigen::VectorXf&)> act;
};

/// The summary fields of a scored policy.
nlohmann::json score_fields(const Scores& scores) {
  const bool as_good = at_least_as_good(scores.learned, scores.random) &&
                       at_least_as_good(scores.learned, scores.heuristic);
  return {
      {"success_rate", scores.learned.success_rate},
      {"mean_steps_to_goal", scores.learned.mean_steps_to_goal},
      {"random_success_rate", scores.random.success_rate},
      {"heuristic_success_rate", scores.heuristic.success_rate},
      {"best_baseline_success_rate",
       std::max(scores.random.success_rate, scores.heuristic.success_rate)},
      {"policies", {scores.learned.to_json(), scores.random.to_json(), scores.heuristic.to_json()}},
      {"learned_at_least_as_good", as_good},
      {"finding", compare_in_words(scores.learned, scores.random, scores.heuristic)},
  };
}

/// Trains the config's learner on `kwargs` into `run_dir` through the training
/// run, and scores its saved policy against the baselines.
Trained train_and_score(const WindyRunConfig& config, const Kwargs& kwargs,
                        const RunRequest& request, const std::filesystem::path& run_dir,
                        bool quiet) {
  const std::uint64_t seed = request.options.seed;
  ScoredTrainee<TileSarsaTrainee>::CarMaker make = [&config, kwargs] {
    return make_env<Eigen::VectorXf, int>(config.env, kwargs);
  };
  RunSetup setup =
      run_setup(request, "windy_mountain_car",
                fmt::format("{}, {}", setting(config, kwargs), config.learner()), run_dir);
  setup.quiet = quiet;
  setup.threads = config.threads;
  setup.evaluation_kind = "greedy";
  setup.resumable = false;         // runs of seconds: an interrupted one is run again
  const Scores* scores = nullptr;  // the trainee's, once it exists
  RunCallbacks callbacks = request.callbacks;
  callbacks.on_finish = [&, app_finish = request.callbacks.on_finish](nlohmann::json& summary,
                                                                      const RunHistory* history) {
    summary.update({{"env", config.env}, {"env_kwargs", kwargs}, {"algo", config.algo}});
    summary.update(score_fields(*scores));
    if (app_finish) app_finish(summary, history);
  };
  TrainingRun training(setup, config.run, callbacks);
  Trained trained;
  if (config.algo == "ppo") {
    const auto probe = make();
    const int obs_size = std::get<Box>(probe->observation_space()).size();
    Ppo agent(obs_size, probe->action_space(), config.ppo.agent, seed);
    // Observations normalised with running statistics: position, speed and wind
    // differ in scale by a thousand; the exported policy carries the statistics.
    ScoredTrainee<PolicyGradientTrainee<int, RolloutAgent>> trainee(
        seed, make, agent, EnvMaker<int>(make), config.ppo.num_envs,
        /*normalize_observation=*/true);
    scores = &trainee.scores();
    trained.summary = training.train(trainee);
    if (trained.summary.value("interrupted", false)) return trained;  // no policy yet
    trained.scores = trainee.scores();
    const auto policy = std::make_shared<LearnedPpo>(rl::load_module(run_dir / "policy.pt"));
    trained.act = [policy](const Eigen::VectorXf& obs) { return policy->act(obs); };
  } else {
    const auto probe = make();
    const TileSarsaConfig agent_config = with_tiling_bounds(config.agent, *probe);
    const auto agent = std::make_shared<TileSarsa>(
        make_tile_coder(agent_config, probe->observation_space()),
        std::get<Discrete>(probe->action_space()).n, agent_config, seed);
    ScoredTrainee<TileSarsaTrainee> trainee(seed, make, *agent, make, config.episodes);
    scores = &trainee.scores();
    trained.summary = training.train(trainee);
    trained.scores = trainee.scores();
    trained.act = [agent](const Eigen::VectorXf& obs) { return agent->greedy(obs.data()); };
  }
  return trained;
}

/// One greedy episode's (position, velocity) path, from the evaluation's first seed.
std::pair<std::vector<double>, std::vector<double>> greedy_trajectory(const WindyRunConfig& config,
                                                                      const Trained& trained,
                                                                      std::uint64_t seed) {
  auto env = make_env<Eigen::VectorXf, int>(config.env, config.env_kwargs);
  Eigen::VectorXf obs = env->reset(derive_seed(seed, "evaluation"));
  std::vector<double> x{obs[0]}, v{obs[1]};
  for (bool done = false; !done;) {
    done = env->step(trained.act(obs), obs).done();
    x.push_back(obs[0]), v.push_back(obs[1]);
  }
  return {x, v};
}

/// policy.png (the greedy action over position x velocity, with a greedy
/// episode's path) and trajectory.png (that path alone).
void plot_policy(const WindyRunConfig& config, const Trained& trained, std::uint64_t seed,
                 const std::filesystem::path& run_dir) {
  const auto [path_x, path_v] = greedy_trajectory(config, trained, seed);
  ActionMap map;
  map.title = "greedy action over position x velocity";
  map.x_label = "position", map.y_label = "velocity";
  map.x_min = mountain_car::kMinPosition, map.x_max = mountain_car::kMaxPosition;
  map.y_min = -mountain_car::kMaxSpeed, map.y_max = mountain_car::kMaxSpeed;
  constexpr int kCells = 72;
  map.actions.resize(kCells, kCells);
  const int obs_size =
      std::get<Box>(make(config.env, config.env_kwargs)->observation_space()).size();
  Eigen::VectorXf obs = Eigen::VectorXf::Zero(obs_size);  // an observed wind is shown at 0
  for (int r = 0; r < kCells; ++r) {
    for (int c = 0; c < kCells; ++c) {
      obs[0] = static_cast<float>(map.x_min + (c + 0.5) * (map.x_max - map.x_min) / kCells);
      obs[1] = static_cast<float>(map.y_min + (r + 0.5) * (map.y_max - map.y_min) / kCells);
      map.actions(r, c) = trained.act(obs);
    }
  }
  map.action_names = {"push left", "no push", "push right"};
  map.path_x = path_x, map.path_y = path_v;
  save_action_map(run_dir / "policy.png", map);
  save_line_plot(run_dir / "trajectory.png",
                 {"a greedy episode in phase space",
                  "position",
                  "velocity",
                  {{"trajectory", path_x, path_v, {plot_colors::kBlue, 2}}}});
}

nlohmann::json run_single(const WindyRunConfig& config, const RunRequest& request,
                          const std::filesystem::path& run_dir) {
  const Trained trained =
      train_and_score(config, config.env_kwargs, request, run_dir, request.quiet);
  if (trained.summary.value("interrupted", false)) return trained.summary;
  if (request.plots) plot_policy(config, trained, request.options.seed, run_dir);
  if (!request.quiet) std::printf("  %s\n", trained.summary["finding"].get<std::string>().c_str());
  return trained.summary;
}

nlohmann::json run_sweep(const WindyRunConfig& config, const RunRequest& request,
                         const std::filesystem::path& run_dir) {
  std::filesystem::remove(run_dir / "interrupted.json");  // a sweep run again goes on from none
  const CommonOptions& options = request.options;
  const bool quiet = request.quiet;
  CsvLog table(run_dir / "sweep.csv",
               {"wind_strength", "learned_success", "random_success", "heuristic_success",
                "learned_steps", "random_steps", "heuristic_steps", "train_seconds"});
  std::vector<double> strengths;
  std::vector<double> success[3], steps[3];
  nlohmann::json rows = nlohmann::json::array();
  bool learned_matches_everywhere = true;
  // The learned success rate minus the best baseline's, at the worst strength.
  double worst_success_gap = std::numeric_limits<double>::infinity();
  double train_seconds = 0;  // over all strengths
  for (double strength : config.sweep_strengths) {
    Kwargs kwargs = config.env_kwargs;
    kwargs["wind_strength"] = fmt::format("{}", strength);
    const auto point_dir = run_dir / fmt::format("wind_{}", strength);
    std::filesystem::create_directories(point_dir);
    const Trained trained = train_and_score(config, kwargs, request, point_dir, /*quiet=*/true);
    if (trained.summary.value("interrupted", false)) {
      // The sweep stops with it; interrupted.json marks the sweep's folder too.
      write_json_file(run_dir / "interrupted.json", trained.summary);
      return trained.summary;
    }
    const Scores& scores = trained.scores;
    const double seconds = trained.summary["train_seconds"].get<double>();
    const PolicyScore* all[3] = {&scores.learned, &scores.random, &scores.heuristic};
    strengths.push_back(strength);
    for (int p = 0; p < 3; ++p) {
      success[p].push_back(all[p]->success_rate);
      // No point where no episode reached the goal: a mean over none is not 0.
      steps[p].push_back(all[p]->success_rate > 0 ? all[p]->mean_steps_to_goal : std::nan(""));
    }
    table.add_row({strength, scores.learned.success_rate, scores.random.success_rate,
                   scores.heuristic.success_rate, scores.learned.mean_steps_to_goal,
                   scores.random.mean_steps_to_goal, scores.heuristic.mean_steps_to_goal, seconds});
    const bool matches = at_least_as_good(scores.learned, scores.heuristic) &&
                         at_least_as_good(scores.learned, scores.random);
    learned_matches_everywhere = learned_matches_everywhere && matches;
    train_seconds += seconds;
    worst_success_gap = std::min(
        worst_success_gap, scores.learned.success_rate -
                               std::max(scores.random.success_rate, scores.heuristic.success_rate));
    const std::string words = compare_in_words(scores.learned, scores.random, scores.heuristic);
    rows.push_back(
        {{"wind_strength", strength},
         {"success_rate", scores.learned.success_rate},
         {"random_success_rate", scores.random.success_rate},
         {"heuristic_success_rate", scores.heuristic.success_rate},
         {"policies",
          {scores.learned.to_json(), scores.random.to_json(), scores.heuristic.to_json()}},
         {"learned_at_least_as_good", matches},
         {"finding", words},
         {"train_seconds", seconds},
         {"run_dir", point_dir.filename().string()}});
    if (!quiet) std::printf("wind_strength %g: %s\n", strength, words.c_str());
    std::fflush(stdout);
  }
  table.flush();
  // The strength is the x axis, not part of the setting.
  Kwargs swept = config.env_kwargs;
  swept.erase("wind_strength");
  const std::string title = setting(config, swept) + ", seed " + std::to_string(options.seed);
  if (request.plots) {
    const Pen kPens[] = {{plot_colors::kBlue, 2}, {plot_colors::kRed, 2}, {plot_colors::kGreen, 2}};
    save_line_plot(run_dir / "sweep.png",
                   {"goal reached vs wind: " + title,
                    "wind strength",
                    "success rate",
                    {{"learned (" + config.learner() + ")", strengths, success[0], kPens[0]},
                     {"random", strengths, success[1], kPens[1]},
                     {"heuristic (push with the motion)", strengths, success[2], kPens[2]}}});
    save_line_plot(run_dir / "sweep_steps.png",
                   {"steps to the goal vs wind: " + title,
                    "wind strength",
                    "mean steps to the goal (successful episodes)",
                    {{"learned (" + config.learner() + ")", strengths, steps[0], kPens[0]},
                     {"random", strengths, steps[1], kPens[1]},
                     {"heuristic (push with the motion)", strengths, steps[2], kPens[2]}}});
  }
  Diagnostics diagnostics;
  if (!learned_matches_everywhere) {
    diagnostics.warn("below_baseline",
                     fmt::format("at some wind strength the learned policy is below a baseline by "
                                 "more than two standard errors (the largest gap in success: "
                                 "{:.1f} points; see sweep.csv): train longer, or try the other "
                                 "learner (algo).",
                                 100 * std::max(0.0, -worst_success_gap)));
  }
  const nlohmann::json summary{{"app", "windy_mountain_car"},
                               {"mode", "sweep"},
                               {"warnings", diagnostics.to_json()},
                               {"env", config.env},
                               {"env_kwargs", config.env_kwargs},
                               {"algo", config.algo},
                               {"seed", options.seed},
                               {"eval_episodes", config.run.eval_episodes},
                               {"learned_at_least_as_good_everywhere", learned_matches_everywhere},
                               {"worst_success_gap", worst_success_gap},
                               {"train_seconds", train_seconds},
                               {"sweep", rows}};
  write_json_file(run_dir / "summary.json", summary);
  if (quiet) return summary;
  std::printf("  the learned policy is %s at every strength\n",
              learned_matches_everywhere ? "at least as good as both baselines"
                                         : "NOT at least as good as the baselines");
  std::printf("  results in %s\n", run_dir.c_str());
  diagnostics.print("windy_mountain_car");
  return summary;
}

}  // namespace

nlohmann::json run(const RunRequest& request) {
  if (!request.resume_dir.empty() || request.stop_after > 0) {
    throw std::invalid_argument("windy_mountain_car has no --resume: each run is a few seconds");
  }
  const CommonOptions& options = request.options;
  WindyRunConfig config;
  Config binder("windy_mountain_car");
  config.bind(binder);
  const bool plain_car = options.env == "MountainCar-v0";
  load_config(binder, options.config, plain_car ? "mountain_car" : "workshop_wind", options.sets,
              shipped_configs());
  if (!options.env.empty() && options.env != config.env) {
    // The config's keywords belong to its own env; --kw still applies.
    if (!config.env_kwargs.empty()) {
      std::printf("windy_mountain_car: --env %s: the config's env_kwargs (for %s) are dropped\n",
                  options.env.c_str(), config.env.c_str());
    }
    config.env = options.env;
    config.env_kwargs.clear();
  }
  for (const auto& [key, value] : parse_kwargs(options.kw)) config.env_kwargs[key] = value;
  config.validate();
  const auto probe = make(config.env, config.env_kwargs);  // bad IDs and keywords fail here
  if (!std::holds_alternative<Discrete>(probe->action_space())) {
    throw std::invalid_argument(config.env + ": this app's learners need discrete actions");
  }
  const auto& keywords = spec(config.env).keywords;
  if (config.sweep && std::none_of(keywords.begin(), keywords.end(), [](const KeywordSpec& k) {
        return k.name == "wind_strength";
      })) {
    throw std::invalid_argument(config.env + " has no wind_strength keyword to sweep");
  }
  if (request.dry_run && config.sweep) {  // one summary for all strengths
    return {{"dry_run", true},
            {"config", binder.to_yaml()},
            {"objectives", {"worst_success_gap", "train_seconds"}}};
  }
  if (request.dry_run) {
    return dry_run_summary(binder, {"success_rate", "mean_steps_to_goal", "random_success_rate",
                                    "heuristic_success_rate", "best_baseline_success_rate"});
  }
  set_torch_threads(config.threads);
  const auto run_dir = prepare_run_dir(options.out, "windy_mountain_car");
  const RunLock lock(run_dir);  // before any file of the run is written
  write_file_atomically(run_dir / "config.yaml", binder.to_yaml());
  return config.sweep ? run_sweep(config, request, run_dir) : run_single(config, request, run_dir);
}

}  // namespace rl::app::windy_mountain_car
