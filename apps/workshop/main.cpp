// workshop: runs every exercise with its default settings and writes
// runs/<time>/REPORT.md and report.html (apps/workshop/report.hpp): a results
// table (metric, target, reached?) with the plots and a video of each
// exercise's final policy.
//
// Each exercise is run by its own app, as a user would run it, into a folder of
// the report; the table is read back from the apps' summary.json files.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "apps/common/app.hpp"
#include "apps/workshop/report.hpp"
#include "rl/files.hpp"

namespace rl::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using workshop::Report;
using workshop::ResultRow;
using workshop::RunSection;

// One run of one app, and what its summary must show.
struct Entry {
  std::string exercise;     ///< "1. Tabular Q-learning on FrozenLake"
  std::string name;         ///< folder of the run inside the report
  std::string description;  ///< what the run is
  std::string app;          ///< executable name
  std::vector<std::string> args;
  std::string metric;  ///< summary.json key
  /// The target: `metric >= threshold`, where the threshold is a number or another
  /// summary key minus a margin.
  double threshold;
  std::string threshold_key;  ///< empty: `threshold` is absolute
  bool at_most = false;       ///< `metric <= threshold` instead (a reproduced failure)
  std::vector<std::string> plots;
  bool report_only = false;  ///< no target: the figure is reported as it is
};

std::vector<Entry> exercises() {
  const std::string ex1 = "1. Tabular Q-learning on FrozenLake";
  const std::string ex2 = "2. DQN on CartPole";
  const std::string ex3 = "3. Policy gradients on LunarLander";
  const std::string ex4 = "4. Windy Mountain Car";
  const std::string ex5 = "5. Hyperparameter study";
  const std::string ex6 = "6. Stock trading";
  const std::string bonus = "Bonus. Cooperative multi-agent";
  const std::string next = "Next steps. Continuous control";
  const std::string rainbow = "Next steps. Rainbow";
  const std::vector<std::string> lake_plots{"learning_curve.png", "q_table.png", "policy.png"};
  const std::vector<std::string> dqn_plots{"returns.png", "loss.png"};
  return {
      {ex1,
       "frozen_lake_workshop",
       "the workshop's own settings, deterministic 4x4",
       "frozen_lake",
       {"--config", "workshop"},
       "success_rate",
       0.0,
       "",
       true,
       lake_plots},
      {ex1,
       "frozen_lake_deterministic",
       "tuned, deterministic 4x4",
       "frozen_lake",
       {"--kw", "is_slippery=false"},
       "success_rate",
       1.0,
       "",
       false,
       lake_plots},
      {ex1,
       "frozen_lake_slippery_4x4",
       "tuned, slippery FrozenLake-v1 (100 steps)",
       "frozen_lake",
       {"--env", "FrozenLake-v1"},
       "success_rate",
       -0.02,
       "optimal_success_rate",
       false,
       lake_plots},
      {ex1,
       "frozen_lake_slippery_8x8",
       "tuned, slippery FrozenLake8x8-v1 (200 steps)",
       "frozen_lake",
       {"--env", "FrozenLake8x8-v1"},
       "success_rate",
       -0.02,
       "optimal_success_rate",
       false,
       lake_plots},
      {ex2,
       "cartpole_dqn_workshop",
       "the workshop's own DQN settings, 50,000 steps",
       "cartpole_dqn",
       {"--config", "workshop"},
       "eval_mean_return",
       0.0,
       "",
       false,
       dqn_plots,
       /*report_only=*/true},
      {ex2,
       "cartpole_dqn_tuned",
       "tuned DQN, CartPole-v1, at most 50,000 steps",
       "cartpole_dqn",
       {},
       "eval_mean_return",
       475.0,
       "",
       false,
       dqn_plots},
      {ex3,
       "lunar_lander_ppo",
       "tuned PPO, LunarLander-v3, at most 1,500,000 steps",
       "lunar_lander",
       {},
       "eval_mean_return",
       200.0,
       "",
       false,
       {"returns.png"}},
      {ex3,
       "cartpole_ppo",
       "tuned PPO, CartPole-v1, at most 100,000 steps",
       "lunar_lander",
       {"--config", "ppo_cartpole"},
       "eval_mean_return",
       475.0,
       "",
       false,
       {"returns.png"}},
      {ex3,
       "lunar_lander_reinforce_workshop",
       "the workshop's REINFORCE, LunarLander-v3, 1,000 episodes (100-episode training mean)",
       "lunar_lander",
       {"--config", "reinforce_workshop"},
       "train_mean_return_100",
       0.0,
       "",
       false,
       {"returns.png"},
       /*report_only=*/true},
      {ex3,
       "lunar_lander_reinforce",
       "REINFORCE with a value baseline, LunarLander-v3 (100-episode training mean)",
       "lunar_lander",
       {"--algo", "reinforce"},
       "train_mean_return_100",
       200.0,
       "",
       false,
       {"returns.png"}},
      {ex3,
       "cartpole_a2c",
       "A2C, CartPole-v1, at most 500,000 steps",
       "lunar_lander",
       {"--config", "a2c_cartpole"},
       "eval_mean_return",
       475.0,
       "",
       false,
       {"returns.png"}},
      {ex4,
       "mountain_car",
       "tile-coded Sarsa(lambda), MountainCar-v0",
       "windy_mountain_car",
       {"--env", "MountainCar-v0"},
       "eval_mean_return",
       -110.0,
       "",
       false,
       {"returns.png", "policy.png"}},
      {ex4,
       "windy_mountain_car_workshop",
       "the workshop's wind (0.05 on the velocity): learned vs the best of random and heuristic",
       "windy_mountain_car",
       {},
       "success_rate",
       -0.02,
       "best_baseline_success_rate",
       false,
       {"policy.png", "trajectory.png"}},
      {ex4,
       "windy_mountain_car_sweep",
       "wind as a force in gusts, strengths 0-1.5, PPO: learned minus best baseline success, "
       "worst strength",
       "windy_mountain_car",
       {"--sweep"},
       "worst_success_gap",
       -0.02,
       "",
       false,
       {"sweep.png", "sweep_steps.png"}},
      {ex5,
       "hyperparameter_study_workshop",
       "the workshop's four DQN configurations, 200 episodes each, one seed and 20 seeds: the "
       "best IQM evaluation",
       "hyperparameter_study",
       {"--config", "workshop", "--workers", "2"},
       "best_iqm_eval",
       0.0,
       "",
       false,
       {"single_seed.png", "seeds.png"},
       /*report_only=*/true},
      {ex6,
       "stock_trading_workshop_env",
       "the workshop's env: DQN on its path 42, then on 100 fresh paths; final portfolio value "
       "on path 42 (from $10,000)",
       "stock_trading",
       {"--env", "WorkshopStockTrading-v0", "--config", "workshop_env"},
       "path_42_final_value",
       0.0,
       "",
       false,
       {"returns.png"},
       /*report_only=*/true},
      {ex6,
       "stock_trading_walk_forward",
       "S&P 500 monthly since 1871, walk-forward over the test decades 1950-2026, DQN and PPO, "
       "5 seeds each: the agent's Sharpe ratio minus buy-and-hold's, after costs",
       "stock_trading",
       {},
       "sharpe_difference_vs_buy_and_hold",
       0.0,
       "",
       false,
       {"equity.png", "folds.png", "position.png"},
       /*report_only=*/true},
      {bonus,
       "multi_agent_coop_goal",
       "CoopGoal-v0 (5x5, two agents), independent Q-learning, 5 seeds: share of greedy "
       "episodes with both on the goal together, team reward (IQM)",
       "multi_agent",
       {},
       "team_together_iqm",
       0.95,
       "",
       false,
       {"learning.png", "team/episode.png"}},
      {bonus,
       "multi_agent_foraging",
       "Level-Based Foraging 8x8-2p-2f-coop (EPyMARL's task), MAPPO, 300k env steps, 5 seeds: "
       "team return of the shipped policies (IQM; EPyMARL's QMIX maximum is 0.96)",
       "multi_agent",
       {"--config", "foraging", "--set", "algos=mappo", "--set", "mappo.total_steps=300000"},
       "mappo_return_iqm",
       0.96,
       "",
       false,
       {"learning.png", "mappo/episode.png"}},
      {next,
       "continuous_control_sac",
       "SAC, Pendulum-v1, at most 20,000 steps: deterministic mean over 100 episodes",
       "continuous_control",
       {},
       "eval_mean_return",
       -200.0,
       "",
       false,
       {"returns.png", "losses.png"}},
      {rainbow,
       "cartpole_rainbow",
       "Rainbow (C51, noisy layers, dueling, prioritized replay, 3-step, Double), CartPole-v1: "
       "greedy mean over 100 episodes",
       "cartpole_dqn",
       {"--config", "rainbow"},
       "eval_mean_return",
       475.0,
       "",
       false,
       dqn_plots},
  };
}

// The apps sit beside this one when installed, and in sibling folders of the
// build tree.
fs::path find_app(const std::string& app) {
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  for (const fs::path& candidate : {self / app, self.parent_path() / app / app}) {
    if (fs::exists(candidate)) return candidate;
  }
  throw std::runtime_error("cannot find the app '" + app + "' next to " + self.string());
}

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The run's first filmed episode: its GIF and its MP4, as the summary lists them.
void add_video(RunSection& section, const json& summary, const std::string& folder,
               const fs::path& run_dir) {
  for (const auto& video : summary.value("videos", json::array())) {
    const auto name = video.get<std::string>();
    const auto extension = fs::path(name).extension();
    if (extension == ".gif" && section.gif.empty()) {
      section.gif = folder + "/" + name;
      std::error_code unknown;
      const auto bytes = fs::file_size(run_dir / name, unknown);
      section.gif_bytes = unknown ? 0 : bytes;
    }
    if (extension == ".mp4" && section.mp4.empty()) section.mp4 = folder + "/" + name;
  }
}

int run(int argc, char** argv) {
  CLI::App cli{"workshop: run every exercise with its default settings and write REPORT.md"};
  std::uint64_t seed = 0;
  std::string out;
  cli.add_option("--seed", seed, "seed of every run");
  cli.add_option("--out", out, "report folder (default runs/<time>)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return cli.exit(error);
  }
  fs::path report_dir = out;
  if (report_dir.empty()) report_dir = prepare_run_dir("", "workshop");
  fs::create_directories(report_dir);
  const rl::RunLock lock(report_dir);  // one workshop per folder; each app locks its own

  Report report;
  report.seed = seed;
  int missed = 0;
  for (const Entry& entry : exercises()) {
    const fs::path run_dir = report_dir / entry.name;
    std::string command = quoted(find_app(entry.app).string());
    for (const auto& arg : entry.args) command += " " + quoted(arg);
    command += fmt::format(" --seed {} --out {}", seed, quoted(run_dir.string()));
    // A video of the final policy's first evaluation episode; the study
    // compares configurations and ships no policy of its own.
    if (entry.app != "hyperparameter_study") command += " --video 1";
    std::fprintf(stderr, "workshop: %s: %s\n", entry.name.c_str(), command.c_str());
    const int status =
        std::system((command + " > " + quoted(run_dir.string() + ".log") + " 2>&1").c_str());
    if (status != 0 || !fs::exists(run_dir / "summary.json")) {
      report.rows.push_back({entry.exercise, entry.description, entry.metric,
                             fmt::format("failed to run (see {}.log)", entry.name), "", "no", ""});
      ++missed;
      continue;
    }
    const json summary = json::parse(read_text_file(run_dir / "summary.json"));
    const double value = summary.at(entry.metric).get<double>();
    const double threshold = entry.threshold_key.empty()
                                 ? entry.threshold
                                 : summary.at(entry.threshold_key).get<double>() + entry.threshold;
    const bool reached = entry.report_only ||
                         (entry.at_most ? value <= threshold + 1e-12 : value >= threshold - 1e-12);
    missed += !reached;
    const std::string target =
        entry.report_only             ? std::string("(reported as measured)")
        : entry.at_most               ? fmt::format("= {:.3f} (reproduces the workshop)", threshold)
        : entry.threshold_key.empty() ? fmt::format(">= {:.3f}", threshold)
                                      : fmt::format(">= {:.3f} ({} {:+.2f})", threshold,
                                                    entry.threshold_key, entry.threshold);
    report.rows.push_back({entry.exercise, entry.description, entry.metric,
                           fmt::format("{:.4f}", value), target,
                           entry.report_only ? "n/a"
                           : reached         ? "yes"
                                             : "no",
                           fmt::format("{:.3f}", summary.value("train_seconds", 0.0))});
    RunSection section;
    section.title = entry.description;
    section.command = fmt::format("{} {} --seed {}", entry.app, fmt::join(entry.args, " "), seed);
    for (const char* key : {"finding", "hold_bonus"}) {
      if (summary.contains(key)) section.paragraphs.push_back(summary.at(key).get<std::string>());
    }
    for (const auto& row : summary.value("sweep", json::array())) {
      section.bullets.push_back(fmt::format("wind {}: {}", row.at("wind_strength").get<double>(),
                                            row.at("finding").get<std::string>()));
    }
    for (const auto& warning : summary.value("warnings", json::array())) {
      section.warnings.push_back(warning.at("message").get<std::string>());
    }
    for (const auto& plot : entry.plots) {
      if (fs::exists(run_dir / plot)) section.images.push_back(entry.name + "/" + plot);
    }
    add_video(section, summary, entry.name, run_dir);
    report.sections.push_back(std::move(section));
  }

  write_file_atomically(report_dir / "REPORT.md", to_markdown(report));
  write_file_atomically(report_dir / "report.html", to_html(report));
  for (const ResultRow& row : report.rows) {
    std::printf("%s | %s: %s %s (target %s): %s\n", row.exercise.c_str(), row.run.c_str(),
                row.metric.c_str(), row.value.c_str(), row.target.c_str(), row.reached.c_str());
  }
  std::printf("workshop: report written to %s and report.html beside it\n",
              (report_dir / "REPORT.md").c_str());
  if (missed > 0) std::fprintf(stderr, "workshop: %d run(s) missed their target\n", missed);
  return missed == 0 ? 0 : 2;
}

}  // namespace
}  // namespace rl::app

int main(int argc, char** argv) {
  return rl::app::guarded_main("workshop", [&] { return rl::app::run(argc, argv); });
}
