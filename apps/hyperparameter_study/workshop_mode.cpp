#include "apps/hyperparameter_study/workshop_mode.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "apps/common/app_runs.hpp"
#include "apps/hyperparameter_study/workers.hpp"
#include "rl/files.hpp"
#include "rl/interrupt.hpp"
#include "rl/plot.hpp"
#include "rl/robust_stats.hpp"
#include "rl/run_lock.hpp"
#include "rl/stats.hpp"

namespace rl::app::study {

const std::vector<WorkshopConfig>& workshop_configs() {
  static const std::vector<WorkshopConfig> configs{
      {"Conservative", 1e-4, 0.95, 0.99},
      {"Aggressive", 1e-2, 0.99, 0.9},
      {"Balanced", 1e-3, 0.99, 0.95},
      {"Slow Decay", 1e-3, 0.99, 0.999},
  };
  return configs;
}

namespace {

constexpr int kFinalWindow = 50;  // the workshop's "final average": the last 50 episodes

struct TrialResult {
  double eval = 0;       ///< mean return of the evaluation episodes
  double final_avg = 0;  ///< mean training return of the last 50 episodes
  std::vector<double> returns;
  double seconds = 0;
};

/// One configuration's trials, seed by seed.
struct ConfigResults {
  const WorkshopConfig* config;
  std::vector<TrialResult> trials;
  Interval iqm_eval, iqm_final;

  std::vector<double> evals() const {
    std::vector<double> values;
    for (const auto& t : trials) values.push_back(t.eval);
    return values;
  }
  std::vector<double> finals() const {
    std::vector<double> values;
    for (const auto& t : trials) values.push_back(t.final_avg);
    return values;
  }
};

std::string slug(const std::string& name) {
  std::string text;
  for (char c : name) text += c == ' ' ? '_' : static_cast<char>(std::tolower(c));
  return text;
}

/// cartpole_dqn's `workshop` config as the exercise runs it.
std::vector<std::string> trial_sets(const WorkshopConfig& config, const WorkshopOptions& options) {
  return {fmt::format("episode_limit={}", options.episodes),
          fmt::format("total_steps={}", 500 * options.episodes),  // never the limit
          "stop_window=50",
          "stop_mean_return=195",
          "stop_every=50",
          fmt::format("eval_episodes={}", options.eval_episodes),
          "checkpoint_every=0",
          fmt::format("learning_rate={}", config.learning_rate),
          fmt::format("gamma={}", config.gamma),
          fmt::format("epsilon.decay={}", config.epsilon_decay)};
}

std::filesystem::path trial_dir(const WorkshopOptions& options, const WorkshopConfig& config,
                                std::uint64_t seed) {
  return options.out / "trials" / slug(config.name) / fmt::format("seed_{}", seed);
}

/// Trains one trial in-process, or resumes it, unless its run folder already
/// holds its summary (a study run again after a kill or Ctrl-C).
void run_trial(const WorkshopOptions& options, const WorkshopConfig& config, std::uint64_t seed) {
  if (interrupt_requested()) return;
  const auto dir = trial_dir(options, config, seed);
  RunRequest request;
  request.options.config = "workshop";
  request.options.sets = trial_sets(config, options);
  request.options.seed = seed;
  request.options.out = dir.string();
  request.quiet = true;
  // The single-seed runs keep their plots, the workshop's comparison; the
  // other seeds' curves are in seeds.png.
  request.plots = seed == options.first_seed;
  request.callbacks.on_finish = [](nlohmann::json& summary, const RunHistory* history) {
    if (history) summary["episode_returns"] = history->episode_returns;
  };
  run_or_resume("cartpole_dqn", request);
}

TrialResult read_trial(const std::filesystem::path& dir) {
  const auto summary = nlohmann::json::parse(read_text_file(dir / "summary.json"));
  TrialResult result;
  result.eval = summary.at("eval_mean_return").get<double>();
  result.returns = summary.at("episode_returns").get<std::vector<double>>();
  result.final_avg = trailing_mean(result.returns, kFinalWindow);
  result.seconds = summary.at("train_seconds").get<double>();
  return result;
}

/// The configurations in order of a score, best first.
struct Ranking {
  std::vector<std::size_t> order;
  std::vector<double> score;  ///< per configuration
  /// Whether the k-th and the next score the same (a single seed's 500.0
  /// and 500.0 rank nothing).
  bool tied(std::size_t k) const { return score[order[k]] == score[order[k + 1]]; }
  /// The configurations in runs of equal score, best run first.
  std::vector<std::vector<std::size_t>> groups() const {
    std::vector<std::vector<std::size_t>> runs;
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (k == 0 || !tied(k - 1)) runs.emplace_back();
      runs.back().push_back(order[k]);
    }
    return runs;
  }
  /// Whether `other` ranks every pair that this one ranks strictly the same
  /// way (a tie here claims nothing, so any order of it agrees).
  bool agrees_with(const Ranking& other) const {
    for (std::size_t a = 0; a < score.size(); ++a) {
      for (std::size_t b = 0; b < score.size(); ++b) {
        if (score[a] > score[b] && !(other.score[a] > other.score[b])) return false;
      }
    }
    return true;
  }
};

Ranking ranking(const std::vector<double>& score) {
  Ranking r{std::vector<std::size_t>(score.size()), score};
  std::iota(r.order.begin(), r.order.end(), 0);
  std::stable_sort(r.order.begin(), r.order.end(),
                   [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  return r;
}

/// "A > B = C > D": ties named as such.
std::string ranking_text(const std::vector<ConfigResults>& results, const Ranking& ranking) {
  std::string text;
  for (std::size_t k = 0; k < ranking.order.size(); ++k) {
    if (k > 0) text += ranking.tied(k - 1) ? " = " : " > ";
    text += results[ranking.order[k]].config->name;
  }
  return text;
}

constexpr std::size_t kSmoothing = 10;  // episodes in the curves' moving average

/// The mean over seeds of each seed's smoothed return at each episode, with a
/// bootstrap band, over the seeds whose runs lasted that long. A run stops once
/// its 50-episode mean reaches 195, so the seeds left are the ones that have not
/// solved it: the curve ends where fewer than half of them are left.
struct Curve {
  std::vector<double> episode, mean, low, high;
};

Curve mean_curve(const ConfigResults& results, Rng& rng) {
  std::size_t longest = 0;
  for (const auto& t : results.trials) longest = std::max(longest, t.returns.size());
  Curve curve;
  BootstrapOptions band;
  band.resamples = 300;  // per episode: a band to look at, not a result to quote
  std::vector<std::vector<double>> smoothed;
  for (const auto& t : results.trials) smoothed.push_back(moving_mean(t.returns, kSmoothing));
  for (std::size_t e = 0; e < longest; ++e) {
    std::vector<double> at;
    for (const auto& returns : smoothed) {
      if (e < returns.size()) at.push_back(returns[e]);
    }
    if (2 * at.size() < smoothed.size() || at.size() < 2) break;
    curve.episode.push_back(static_cast<double>(e + 1));
    const auto interval = bootstrap_interval(
        {at}, [](const TaskScores& s) { return mean_std(s[0]).mean; }, rng, band);
    curve.mean.push_back(interval.estimate);
    curve.low.push_back(interval.low);
    curve.high.push_back(interval.high);
  }
  return curve;
}

void plot_single_seed(const std::vector<ConfigResults>& results, std::uint64_t seed,
                      const std::filesystem::path& path) {
  LinePlot plot{fmt::format("Hyperparameter comparison on CartPole-v1 (seed {})", seed),
                "episode",
                "episode return",
                {}};
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& trial = results[i].trials.front();
    std::vector<double> episode(trial.returns.size());
    std::iota(episode.begin(), episode.end(), 1.0);
    plot.series.push_back({fmt::format("{} (final: {:.1f}, eval: {:.1f})", results[i].config->name,
                                       trial.final_avg, trial.eval),
                           episode,
                           trial.returns,
                           {series_color(i), 1}});
  }
  save_line_plot(path, plot);
}

void plot_seeds(const std::vector<ConfigResults>& results, int seeds, Rng& rng,
                const std::filesystem::path& path) {
  LinePlot plot{fmt::format("Mean training return over {} seeds ({}-episode moving average, while "
                            "half still train), 95 % bootstrap band",
                            seeds, kSmoothing),
                "episode",
                "episode return",
                {}};
  for (std::size_t i = 0; i < results.size(); ++i) {
    const Curve curve = mean_curve(results[i], rng);
    const Color color = series_color(i);
    plot.series.push_back({results[i].config->name, curve.episode, curve.mean, {color, 2}});
    plot.bands.push_back({curve.episode, curve.low, curve.high, color});
  }
  save_line_plot(path, plot);
}

/// Whether the single-seed ranking survives, in plain words.
std::string verdict(const std::vector<ConfigResults>& results, const Ranking& single,
                    const Ranking& iqm, const std::vector<std::vector<Interval>>& improvement,
                    int seeds, int eval_episodes) {
  const auto& single_order = single.order;
  std::ostringstream text;
  text << fmt::format("On one seed alone the evaluation ranks {}. Over {} seeds the IQM ranks {}",
                      ranking_text(results, single), seeds, ranking_text(results, iqm));
  text << (single.agrees_with(iqm) ? ": the same order. " : ": a different order. ");
  if (single.tied(0)) {
    text << "The single seed has no winner: its best scores tie. ";
  } else if (single_order.front() != iqm.order.front()) {
    text << fmt::format("The single-seed winner, {}, is not the winner over seeds ({}). ",
                        results[single_order.front()].config->name,
                        results[iqm.order.front()].config->name);
  }
  // Each step of the single-seed ranking claims that every configuration
  // above it beats every one just below it; within a tie it claims nothing.
  std::vector<std::string> reversed, unclear;
  const auto groups = single.groups();
  for (std::size_t g = 0; g + 1 < groups.size(); ++g) {
    for (const std::size_t a : groups[g]) {
      for (const std::size_t b : groups[g + 1]) {
        const Interval& p = improvement[a][b];
        const std::string step =
            fmt::format("{} over {} (P = {:.2f}, [{:.2f}, {:.2f}])", results[a].config->name,
                        results[b].config->name, p.estimate, p.low, p.high);
        if (p.high < 0.5) {
          reversed.push_back(step);
        } else if (p.low <= 0.5) {
          unclear.push_back(step);
        }
      }
    }
  }
  if (reversed.empty() && unclear.empty()) {
    text << "Every step of the single-seed ranking holds with 95 % confidence: the probability "
            "that the higher-ranked configuration beats the next on a fresh seed is above 0.5 "
            "for each pair. ";
  }
  if (!reversed.empty()) {
    text << fmt::format(
        "Over seeds these steps of the single-seed ranking are reversed, with 95 % confidence "
        "(P is the probability that the first evaluates higher than the second on a fresh "
        "seed): {}. ",
        fmt::join(reversed, "; "));
  }
  if (!unclear.empty()) {
    text << fmt::format("These steps are not supported: their P could be 0.5, a coin toss: {}. ",
                        fmt::join(unclear, "; "));
  }
  if (!reversed.empty() || !unclear.empty()) {
    text << fmt::format(
        "One seed and a {}-episode evaluation cannot rank these configurations; several seeds "
        "and an interval can, and where the interval covers 0.5 the honest answer is that they "
        "cannot be told apart.",
        eval_episodes);
  }
  return text.str();
}

}  // namespace

nlohmann::json run_workshop_mode(const WorkshopOptions& options) {
  if (options.seeds < 1) throw std::invalid_argument("seeds must be at least 1");
  if (options.episodes < 1) throw std::invalid_argument("episodes must be at least 1");
  if (options.eval_episodes < 1) throw std::invalid_argument("eval_episodes must be at least 1");
  std::filesystem::create_directories(options.out);
  // One comparison per folder (each trial's run locks its own). A study file's
  // folder is not locked: commands that share its storage share it on purpose.
  const RunLock lock(options.out);
  const auto& configs = workshop_configs();
  const int jobs = static_cast<int>(configs.size()) * options.seeds;
  if (!options.quiet) {
    fmt::print("hyperparameter_study: {} trials ({} configurations x {} seeds) on {} worker(s)\n",
               jobs, configs.size(), options.seeds, options.workers);
    std::fflush(stdout);
  }
  // Seed-major order: the single-seed runs come first.
  run_in_workers(options.workers, jobs, [&](int job) {
    run_trial(options, configs[static_cast<std::size_t>(job) % configs.size()],
              options.first_seed + static_cast<std::uint64_t>(job) / configs.size());
  });
  if (interrupt_requested()) {
    if (!options.quiet) {
      fmt::print(
          "hyperparameter_study: interrupted; the runs in progress are checkpointed: run the "
          "same command again to go on\n");
    }
    return {{"app", "hyperparameter_study"}, {"mode", "workshop"}, {"interrupted", true}};
  }

  std::vector<ConfigResults> results;
  Rng rng(derive_seed(0, "workshop bootstrap"));
  BootstrapOptions bootstrap;
  bootstrap.resamples = options.resamples;
  for (const auto& config : configs) {
    ConfigResults r{&config, {}, {}, {}};
    for (int i = 0; i < options.seeds; ++i) {
      r.trials.push_back(read_trial(trial_dir(options, config, options.first_seed + i)));
    }
    r.iqm_eval = iqm_interval({r.evals()}, rng, bootstrap);
    r.iqm_final = iqm_interval({r.finals()}, rng, bootstrap);
    results.push_back(std::move(r));
  }
  std::vector<std::vector<Interval>> improvement(results.size(),
                                                 std::vector<Interval>(results.size()));
  for (std::size_t a = 0; a < results.size(); ++a) {
    for (std::size_t b = 0; b < results.size(); ++b) {
      if (a != b) {
        improvement[a][b] = probability_of_improvement_interval(
            {results[a].evals()}, {results[b].evals()}, rng, bootstrap);
      }
    }
  }
  std::vector<double> single_eval, iqm_eval;
  for (const auto& r : results) {
    single_eval.push_back(r.trials.front().eval);
    iqm_eval.push_back(r.iqm_eval.estimate);
  }
  const Ranking single = ranking(single_eval);
  const Ranking iqm = ranking(iqm_eval);
  const std::string words =
      verdict(results, single, iqm, improvement, options.seeds, options.eval_episodes);
  plot_single_seed(results, options.first_seed, options.out / "single_seed.png");
  plot_seeds(results, options.seeds, rng, options.out / "seeds.png");

  nlohmann::json config_rows = nlohmann::json::array();
  for (std::size_t a = 0; a < results.size(); ++a) {
    const auto& r = results[a];
    nlohmann::json beats = nlohmann::json::object();
    for (std::size_t b = 0; b < results.size(); ++b) {
      if (a == b) continue;
      const Interval& p = improvement[a][b];
      beats[results[b].config->name] = {{"estimate", p.estimate}, {"ci", {p.low, p.high}}};
    }
    config_rows.push_back({{"name", r.config->name},
                           {"learning_rate", r.config->learning_rate},
                           {"gamma", r.config->gamma},
                           {"epsilon_decay", r.config->epsilon_decay},
                           {"single_seed_eval", r.trials.front().eval},
                           {"single_seed_final_avg", r.trials.front().final_avg},
                           {"iqm_eval", r.iqm_eval.estimate},
                           {"iqm_eval_ci", {r.iqm_eval.low, r.iqm_eval.high}},
                           {"iqm_final_avg", r.iqm_final.estimate},
                           {"iqm_final_avg_ci", {r.iqm_final.low, r.iqm_final.high}},
                           {"seeds", options.seeds},
                           {"evals", r.evals()},
                           {"probability_of_improvement", beats}});
  }
  double seconds = 0;
  for (const auto& r : results) {
    for (const auto& t : r.trials) seconds += t.seconds;
  }
  const nlohmann::json summary{{"app", "hyperparameter_study"},
                               {"mode", "workshop"},
                               {"episodes", options.episodes},
                               {"eval_episodes", options.eval_episodes},
                               {"seeds", options.seeds},
                               {"first_seed", options.first_seed},
                               {"best_iqm_eval", iqm_eval[iqm.order.front()]},
                               {"bootstrap_resamples", options.resamples},
                               {"configs", config_rows},
                               {"single_seed_ranking", ranking_text(results, single)},
                               {"iqm_ranking", ranking_text(results, iqm)},
                               {"ranking_survives", single.agrees_with(iqm)},
                               {"finding", words},
                               {"train_seconds", seconds}};
  write_json_file(options.out / "summary.json", summary);

  std::ostringstream report;
  report << "# Hyperparameter study: the workshop's four DQN configurations on CartPole-v1\n\n";
  report << fmt::format(
      "Each: cartpole_dqn's `workshop` agent, {} training episodes (stopping at a 50-episode "
      "mean of 195, looked at every 50), evaluated over {} episodes.\n\n",
      options.episodes, options.eval_episodes);
  report << fmt::format("## One seed ({}), as the workshop runs it\n\n", options.first_seed);
  report << "| configuration | lr | gamma | epsilon "
            "decay | final training avg (50 ep.) | evaluation |\n| --- | --- | --- | --- | --- "
            "| --- |\n";
  for (const auto& r : results) {
    report << fmt::format("| {} | {} | {} | {} | {:.1f} | {:.1f} |\n", r.config->name,
                          r.config->learning_rate, r.config->gamma, r.config->epsilon_decay,
                          r.trials.front().final_avg, r.trials.front().eval);
  }
  report << fmt::format(
      "\n![single seed](single_seed.png)\n\n## {} seeds: interquartile means with 95 % "
      "stratified-bootstrap intervals\n\n| configuration | IQM evaluation | 95 % CI | IQM final "
      "training avg | 95 % CI |\n| --- | --- | --- | --- | --- |\n",
      options.seeds);
  for (const auto& r : results) {
    report << fmt::format("| {} | {:.1f} | [{:.1f}, {:.1f}] | {:.1f} | [{:.1f}, {:.1f}] |\n",
                          r.config->name, r.iqm_eval.estimate, r.iqm_eval.low, r.iqm_eval.high,
                          r.iqm_final.estimate, r.iqm_final.low, r.iqm_final.high);
  }
  report << "\nProbability that the row's configuration evaluates higher than the column's on a "
            "fresh seed (95 % CI):\n\n|  |";
  for (const auto& r : results) report << " " << r.config->name << " |";
  report << "\n| --- |";
  for (std::size_t i = 0; i < results.size(); ++i) report << " --- |";
  report << "\n";
  for (std::size_t a = 0; a < results.size(); ++a) {
    report << "| " << results[a].config->name << " | ";
    for (std::size_t b = 0; b < results.size(); ++b) {
      const Interval& p = improvement[a][b];
      report << (a == b ? std::string("")
                        : fmt::format("{:.2f} [{:.2f}, {:.2f}]", p.estimate, p.low, p.high))
             << " | ";
    }
    report << "\n";
  }
  report << "\n![seeds](seeds.png)\n\n## What it means\n\n" << words << "\n";
  write_file_atomically(options.out / "REPORT.md", report.str());

  if (!options.quiet) {
    fmt::print("\nOne seed (the workshop's table):\n");
    for (const auto& r : results) {
      fmt::print("  {:<13} final training avg {:6.1f}   evaluation {:6.1f}\n", r.config->name,
                 r.trials.front().final_avg, r.trials.front().eval);
    }
    fmt::print("\n{} seeds (IQM, 95 % bootstrap CI):\n", options.seeds);
    for (const auto& r : results) {
      fmt::print(
          "  {:<13} evaluation {:6.1f} [{:6.1f}, {:6.1f}]   final training avg {:6.1f} "
          "[{:6.1f}, {:6.1f}]\n",
          r.config->name, r.iqm_eval.estimate, r.iqm_eval.low, r.iqm_eval.high,
          r.iqm_final.estimate, r.iqm_final.low, r.iqm_final.high);
    }
    fmt::print("\n{}\n  results in {}\n", words, options.out.string());
  }
  return summary;
}

}  // namespace rl::app::study
