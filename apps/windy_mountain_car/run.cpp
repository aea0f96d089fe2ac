// windy_mountain_car: exercise 4, the workshop's custom Mountain Car with wind,
// and MountainCar-v0 itself, solved by linear Sarsa(lambda) on tile codes
// (algo: tile_sarsa) or by PPO (algo: ppo, ppo_learner.hpp).
//
// One run trains on the chosen env and wind (--env, --kw wind_strength=...),
// keeps the best policy of periodic greedy checks, then scores three policies
// over the same evaluation episodes: the learned one, uniformly random actions,
// and the classic heuristic (push in the direction of motion). It says in
// plain words what it found and writes config.yaml, progress.csv, tensorboard/,
// returns.png, policy.png (the greedy action over position x velocity, with a
// trajectory), trajectory.png (that trajectory in phase space), policy.txt
// (tile_sarsa's weights) or policy.pt (PPO's TorchScript policy) and
// summary.json (success_rate of each policy).
//
// --sweep trains and scores at every wind strength of `sweep_strengths` and
// plots the three success rates (sweep.png) and steps to the goal
// (sweep_steps.png) against the strength; sweep.csv and summary.json list them.

#include "apps/windy_mountain_car/run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "agents/linear/tile_sarsa.hpp"
#include "agents/torch_runtime.hpp"
#include "apps/windy_mountain_car/policy_score.hpp"
#include "apps/windy_mountain_car/ppo_learner.hpp"
#include "envs/classic_control/mountain_car.hpp"
#include "envs/classic_control/windy_mountain_car.hpp"
#include "envs/registry.hpp"
#include "rl/csv_log.hpp"
#include "rl/diagnostics.hpp"
#include "rl/evaluation.hpp"
#include "rl/files.hpp"
#include "rl/plot.hpp"
#include "rl/progress.hpp"
#include "rl/stats.hpp"
#include "rl/tensorboard.hpp"

namespace rl::app::windy_mountain_car {
namespace {

struct WindyRunConfig {
  std::string env = "WindyMountainCar-v0";
  Kwargs env_kwargs;
  std::string algo = "tile_sarsa";  ///< tile_sarsa | ppo
  TileSarsaConfig agent;
  PpoLearnerConfig ppo;
  int episodes = 1000;       ///< tile_sarsa: training episodes
  int check_every = 50;      ///< greedy check every this many episodes (0 = off)
  int check_episodes = 100;  ///< episodes per check
  int eval_episodes = 1000;  ///< per policy
  int threads = 1;           ///< LibTorch threads (PPO); results depend on the count
  std::vector<double> sweep_strengths = {0.0, 0.5, 1.0, 1.5, 2.0};
  bool sweep = false;  ///< train and score at every strength (--sweep)

  void bind(Config& binder) {
    binder.bind("env", &env, "environment ID");
    binder.bind("env_kwargs", &env_kwargs, "environment keywords");
    binder.bind_choice("algo", &algo, {"tile_sarsa", "ppo"}, "the learner");
    agent.bind(binder);
    ppo.bind(binder);
    binder.bind("episodes", &episodes, "tile_sarsa: training episodes");
    binder.bind("check_every", &check_every,
                "tile_sarsa: greedy check every this many episodes; the checked policy that "
                "reaches the goal most often (then: best return) is kept (0 = keep the last)");
    binder.bind("check_episodes", &check_episodes, "episodes per greedy check");
    binder.bind("eval_episodes", &eval_episodes, "evaluation episodes per policy");
    binder.bind("threads", &threads, "LibTorch threads (PPO)");
    binder.bind("sweep_strengths", &sweep_strengths, "wind strengths of --sweep");
    binder.bind("sweep", &sweep, "train and score at every wind strength of sweep_strengths");
  }
  void validate() const {
    if (episodes < 1) throw std::invalid_argument("episodes must be at least 1");
    if (check_every < 0 || check_episodes < 1) {
      throw std::invalid_argument("check_every must be >= 0 and check_episodes >= 1");
    }
    if (eval_episodes < 1) throw std::invalid_argument("eval_episodes must be at least 1");
    if (threads < 1) throw std::invalid_argument("threads must be at least 1");
    if (sweep_strengths.empty()) throw std::invalid_argument("sweep_strengths is empty");
    agent.validate();
    ppo.validate();
  }
  /// The learner's name in plots and reports.
  std::string learner() const { return algo == "ppo" ? "PPO" : "tile-coded Sarsa(lambda)"; }
};

using CarEnv = Env<Eigen::VectorXf, int>;

struct TrainedPolicy {
  std::function<int(const Eigen::VectorXf&)> act;          ///< the greedy policy
  std::function<void(const std::filesystem::path&)> save;  ///< into the run folder
  std::string policy_file;                                 ///< policy.txt | policy.pt
  std::int64_t env_steps = 0;
  std::vector<double> returns, lengths;
  std::vector<std::uint8_t> reached;
  double best_check = -std::numeric_limits<double>::infinity();  ///< its mean return
  double best_check_success = 0;
  int best_check_episode = 0;
  double seconds = 0;
};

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

/// Where one run logs its episodes (a sweep's runs log nothing).
struct TrainingLogs {
  CsvLog progress;
  TensorBoardWriter tensorboard;
};

/// Trains fresh tile-coded Sarsa on `kwargs`; logs every episode to `logs` if given.
TrainedPolicy train_tile_sarsa(const WindyRunConfig& config, const Kwargs& kwargs,
                               std::uint64_t seed, TrainingLogs* logs) {
  auto env = make_env<Eigen::VectorXf, int>(config.env, kwargs);
  auto check_env = make_env<Eigen::VectorXf, int>(config.env, kwargs);
  TrainedPolicy result;
  const TileSarsaConfig agent_config = with_tiling_bounds(config.agent, *env);
  const auto owned =
      std::make_shared<TileSarsa>(make_tile_coder(agent_config, env->observation_space()),
                                  std::get<Discrete>(env->action_space()).n, agent_config, seed);
  TileSarsa& agent = *owned;
  result.act = [owned](const Eigen::VectorXf& obs) { return owned->greedy(obs.data()); };
  result.save = [owned](const std::filesystem::path& dir) { owned->save(dir / "policy.txt"); };
  result.policy_file = "policy.txt";
  Eigen::VectorXd best_weights = agent.weights();
  double best_rank = -std::numeric_limits<double>::infinity();
  const auto start = std::chrono::steady_clock::now();
  for (int episode = 0; episode < config.episodes; ++episode) {
    const auto record = agent.train_episode(
        *env, episode == 0 ? std::optional<std::uint64_t>(derive_seed(seed, "env")) : std::nullopt);
    result.returns.push_back(record.episode_return);
    result.lengths.push_back(record.length);
    result.reached.push_back(record.terminated);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (logs) {
      logs->progress.add_row({double(episode + 1), double(agent.steps()), record.episode_return,
                              double(record.length), double(record.terminated), agent.epsilon(),
                              seconds});
      logs->tensorboard.add_scalar("charts/episodic_return", record.episode_return, agent.steps());
      logs->tensorboard.add_scalar("charts/episodic_length", record.length, agent.steps());
    }
    const bool last = episode + 1 == config.episodes;
    if (config.check_every > 0 && ((episode + 1) % config.check_every == 0 || last)) {
      const auto check = evaluate<Eigen::VectorXf, int>(
          *check_env, config.check_episodes, derive_seed(seed, "check"),
          [&](const Eigen::VectorXf& obs) { return agent.greedy(obs.data()); });
      // Ranked by goals reached first (what the app reports), then by return.
      const PolicyScore score = score_policy("check", check);
      const double rank = score.success_rate * 1e6 + score.mean_return;
      if (rank > best_rank) {
        best_rank = rank, result.best_check_episode = episode + 1;
        result.best_check = score.mean_return, result.best_check_success = score.success_rate;
        best_weights = agent.weights();
      }
    }
  }
  if (config.check_every > 0) agent.set_weights(best_weights);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.env_steps = agent.steps();
  return result;
}

/// Trains fresh PPO on `kwargs` (its final policy: no checks); logs as above.
TrainedPolicy train_ppo_policy(const WindyRunConfig& config, const Kwargs& kwargs,
                               std::uint64_t seed, TrainingLogs* logs) {
  TrainedPolicy result;
  const auto start = std::chrono::steady_clock::now();
  auto [policy, env_steps] = train_ppo(
      config.ppo, config.env, kwargs, seed,
      [&](const EpisodeRecord& episode, std::int64_t steps, double seconds) {
        result.returns.push_back(episode.episode_return);
        result.lengths.push_back(episode.length);
        result.reached.push_back(episode.terminated);
        if (!logs) return;
        logs->progress.add_row({double(result.returns.size()), double(steps),
                                episode.episode_return, double(episode.length),
                                double(episode.terminated), 0.0, seconds});
        logs->tensorboard.add_scalar("charts/episodic_return", episode.episode_return, steps);
        logs->tensorboard.add_scalar("charts/episodic_length", episode.length, steps);
      });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.env_steps = env_steps;
  const auto owned = std::make_shared<LearnedPpo>(std::move(policy));
  result.act = [owned](const Eigen::VectorXf& obs) { return owned->act(obs); };
  result.save = [owned](const std::filesystem::path& dir) { owned->save(dir / "policy.pt"); };
  result.policy_file = "policy.pt";
  return result;
}

TrainedPolicy train(const WindyRunConfig& config, const Kwargs& kwargs, std::uint64_t seed,
                    TrainingLogs* logs) {
  return config.algo == "ppo" ? train_ppo_policy(config, kwargs, seed, logs)
                              : train_tile_sarsa(config, kwargs, seed, logs);
}

struct Scores {
  PolicyScore learned, random, heuristic;
};

Scores score_all(const WindyRunConfig& config, const Kwargs& kwargs, const TrainedPolicy& learned,
                 std::uint64_t seed) {
  auto env = make_env<Eigen::VectorXf, int>(config.env, kwargs);
  const std::uint64_t eval_seed = derive_seed(seed, "evaluation");
  Rng random_actions(derive_seed(seed, "random_policy"));
  const int actions = std::get<Discrete>(env->action_space()).n;
  auto run = [&](const char* name, const std::function<int(const Eigen::VectorXf&)>& act) {
    return score_policy(name,
                        evaluate<Eigen::VectorXf, int>(*env, config.eval_episodes, eval_seed, act));
  };
  return {
      run("learned", learned.act),
      run("random", [&](const Eigen::VectorXf&) { return uniform_int(random_actions, actions); }),
      run("heuristic", [](const Eigen::VectorXf& obs) { return mountain_car_heuristic(obs); })};
}

/// One greedy episode's (position, velocity) path, from the evaluation's first seed.
std::pair<std::vector<double>, std::vector<double>> greedy_trajectory(const WindyRunConfig& config,
                                                                      const Kwargs& kwargs,
                                                                      const TrainedPolicy& learned,
                                                                      std::uint64_t seed) {
  auto env = make_env<Eigen::VectorXf, int>(config.env, kwargs);
  Eigen::VectorXf obs = env->reset(derive_seed(seed, "evaluation"));
  std::vector<double> x{obs[0]}, v{obs[1]};
  for (bool done = false; !done;) {
    done = env->step(learned.act(obs), obs).done();
    x.push_back(obs[0]), v.push_back(obs[1]);
  }
  return {x, v};
}

std::string setting(const WindyRunConfig& config, const Kwargs& kwargs) {
  std::string text = config.env;
  for (const auto& [key, value] : kwargs) text += fmt::format(" {}={}", key, value);
  return text;
}

nlohmann::json run_single(WindyRunConfig& config, const CommonOptions& options, bool quiet,
                          const std::filesystem::path& run_dir) {
  TrainingLogs logs{CsvLog(run_dir / "progress.csv", {"episode", "env_steps", "return", "length",
                                                      "reached_goal", "epsilon", "seconds"}),
                    TensorBoardWriter(run_dir / "tensorboard")};
  const bool by_steps = config.algo == "ppo";
  std::optional<ProgressLine> line;
  if (!quiet)
    line.emplace("windy_mountain_car", by_steps ? config.ppo.agent.total_steps : config.episodes,
                 by_steps ? "steps" : "episodes");
  const auto trained = train(config, config.env_kwargs, options.seed, &logs);
  if (line) {
    line->finish(by_steps ? trained.env_steps : std::int64_t(trained.returns.size()),
                 trained.env_steps, trailing_mean(trained.returns, 100));
  }
  logs.progress.flush();
  logs.tensorboard.flush();
  trained.save(run_dir);
  const Scores scores = score_all(config, config.env_kwargs, trained, options.seed);
  const std::string words = compare_in_words(scores.learned, scores.random, scores.heuristic);

  std::vector<double> episode_numbers(trained.returns.size());
  for (std::size_t i = 0; i < episode_numbers.size(); ++i) episode_numbers[i] = double(i + 1);
  save_line_plot(run_dir / "returns.png",
                 {fmt::format("{}, {}, seed {}", setting(config, config.env_kwargs),
                              config.learner(), options.seed),
                  "episode",
                  "episode return",
                  {{"episode return", episode_numbers, trained.returns, "b"},
                   {"moving average (100 episodes)", episode_numbers,
                    moving_mean(trained.returns, 100), "r2"}}});
  const auto [path_x, path_v] = greedy_trajectory(config, config.env_kwargs, trained, options.seed);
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
  save_line_plot(run_dir / "trajectory.png", {"a greedy episode in phase space",
                                              "position",
                                              "velocity",
                                              {{"trajectory", path_x, path_v, "b2"}}});

  Diagnostics diagnostics;
  if (scores.learned.success_rate == 0) {
    diagnostics.warn("never_reached_goal",
                     fmt::format("the learned policy never reached the goal in {} greedy "
                                 "episodes: train longer (episodes, or ppo.total_steps with "
                                 "algo=ppo), or check that the reward is not too sparse to learn "
                                 "from (reward=progress).",
                                 config.eval_episodes));
  } else if (!at_least_as_good(scores.learned, scores.random) ||
             !at_least_as_good(scores.learned, scores.heuristic)) {
    diagnostics.warn("below_baseline",
                     fmt::format("the learned policy reaches the goal in {:.1f} % of episodes, "
                                 "below a baseline by more than two standard errors ({}): train "
                                 "longer, or try the other learner (algo).",
                                 100 * scores.learned.success_rate, words));
  }
  nlohmann::json summary{
      {"app", "windy_mountain_car"},
      {"env", config.env},
      {"env_kwargs", config.env_kwargs},
      {"algo", config.algo},
      {"seed", options.seed},
      {"success_rate", scores.learned.success_rate},
      {"mean_steps_to_goal", scores.learned.mean_steps_to_goal},
      {"eval_mean_return", scores.learned.mean_return},
      {"eval_episodes", config.eval_episodes},
      {"random_success_rate", scores.random.success_rate},
      {"heuristic_success_rate", scores.heuristic.success_rate},
      {"best_baseline_success_rate",
       std::max(scores.random.success_rate, scores.heuristic.success_rate)},
      {"policies", {scores.learned.to_json(), scores.random.to_json(), scores.heuristic.to_json()}},
      {"learned_at_least_as_good", at_least_as_good(scores.learned, scores.random) &&
                                       at_least_as_good(scores.learned, scores.heuristic)},
      {"finding", words},
      {"episodes", trained.returns.size()},
      {"env_steps", trained.env_steps},
      {"policy_file", trained.policy_file},
      {"best_check_return", trained.best_check},
      {"best_check_success_rate", trained.best_check_success},
      {"best_check_episode", trained.best_check_episode},
      {"train_seconds", trained.seconds},
      {"train_mean_return_100", trailing_mean(trained.returns, 100)},
      {"warnings", diagnostics.to_json()},
  };
  write_json_file(run_dir / "summary.json", summary);
  if (quiet) return summary;
  std::printf("%s, seed %llu\n", setting(config, config.env_kwargs).c_str(),
              static_cast<unsigned long long>(options.seed));
  std::printf("  learned greedy policy: mean return %.1f over %d episodes\n",
              scores.learned.mean_return, config.eval_episodes);
  std::printf("  %s\n", words.c_str());
  std::printf("  trained %s for %zu episodes (%lld env steps) in %.2f s\n",
              config.learner().c_str(), trained.returns.size(),
              static_cast<long long>(trained.env_steps), trained.seconds);
  std::printf("  results in %s\n", run_dir.c_str());
  diagnostics.print("windy_mountain_car");
  return summary;
}

nlohmann::json run_sweep(WindyRunConfig& config, const CommonOptions& options, bool quiet,
                         const std::filesystem::path& run_dir) {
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
    const auto trained = train(config, kwargs, options.seed, nullptr);
    const Scores scores = score_all(config, kwargs, trained, options.seed);
    const PolicyScore* all[3] = {&scores.learned, &scores.random, &scores.heuristic};
    strengths.push_back(strength);
    for (int p = 0; p < 3; ++p) {
      success[p].push_back(all[p]->success_rate);
      steps[p].push_back(all[p]->mean_steps_to_goal);
    }
    table.add_row({strength, scores.learned.success_rate, scores.random.success_rate,
                   scores.heuristic.success_rate, scores.learned.mean_steps_to_goal,
                   scores.random.mean_steps_to_goal, scores.heuristic.mean_steps_to_goal,
                   trained.seconds});
    const bool matches = at_least_as_good(scores.learned, scores.heuristic) &&
                         at_least_as_good(scores.learned, scores.random);
    learned_matches_everywhere = learned_matches_everywhere && matches;
    train_seconds += trained.seconds;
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
         {"train_seconds", trained.seconds}});
    if (!quiet) std::printf("wind_strength %g: %s\n", strength, words.c_str());
    std::fflush(stdout);
  }
  table.flush();
  const std::string title =
      setting(config, config.env_kwargs) + ", seed " + std::to_string(options.seed);
  save_line_plot(run_dir / "sweep.png",
                 {"goal reached vs wind: " + title,
                  "wind strength",
                  "success rate",
                  {{"learned (" + config.learner() + ")", strengths, success[0], "b2"},
                   {"random", strengths, success[1], "r2"},
                   {"heuristic (push with the motion)", strengths, success[2], "g2"}}});
  save_line_plot(run_dir / "sweep_steps.png",
                 {"steps to the goal vs wind: " + title,
                  "wind strength",
                  "mean steps to the goal (successful episodes)",
                  {{"learned (" + config.learner() + ")", strengths, steps[0], "b2"},
                   {"random", strengths, steps[1], "r2"},
                   {"heuristic (push with the motion)", strengths, steps[2], "g2"}}});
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
                               {"eval_episodes", config.eval_episodes},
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
  set_torch_threads(config.threads);
  const auto run_dir = prepare_run_dir(options.out, "windy_mountain_car");
  write_file_atomically(run_dir / "config.yaml", binder.to_yaml());
  return config.sweep ? run_sweep(config, options, request.quiet, run_dir)
                      : run_single(config, options, request.quiet, run_dir);
}

}  // namespace rl::app::windy_mountain_car
