#include "apps/hyperparameter_study/study_mode.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "apps/common/app_runs.hpp"
#include "apps/hyperparameter_study/study_report.hpp"
#include "apps/hyperparameter_study/workers.hpp"
#include "rl/csv_log.hpp"
#include "rl/files.hpp"
#include "rl/interrupt.hpp"
#include "rl/random.hpp"
#include "rl/robust_stats.hpp"
#include "rl/stats.hpp"
#include "rl/study/heartbeat.hpp"
#include "rl/study/pruner.hpp"
#include "rl/study/sampler.hpp"
#include "rl/study/storage.hpp"

namespace rl::app::study {
namespace {

using rl::study::Direction;
using rl::study::Params;
using rl::study::StoredTrial;
using rl::study::StudyFile;
using rl::study::Trial;
using rl::study::TrialState;

/// A request for one run of the study's app with `params` on top of the file's settings.
RunRequest request_for(const StudyFile& file, const Params& params) {
  RunRequest request;
  request.options.config = file.config;
  request.options.sets = file.sets;
  for (const auto& set : rl::study::set_arguments(params)) request.options.sets.push_back(set);
  for (const auto& [key, value] : file.env_kwargs) request.options.kw.push_back(key + "=" + value);
  request.quiet = true;
  request.plots = false;  // the study plots what it compares; a trial's PNGs cost more than it
  return request;
}

/// Every parameter at one end of its range (or its first or last choice).
Params corner(const StudyFile& file, bool high) {
  Params params;
  for (const auto& [key, param] : file.params) {
    if (param.type == rl::study::ParamType::kCategorical) {
      params[key] = high ? param.choices.back() : param.choices.front();
    } else if (param.type == rl::study::ParamType::kInt) {
      params[key] = static_cast<std::int64_t>(high ? param.high : param.low);
    } else {
      params[key] = high ? param.high : param.low;
    }
  }
  return params;
}

nlohmann::json dry_run(const StudyFile& file, const Params& params) {
  RunRequest request = request_for(file, params);
  request.dry_run = true;
  try {
    return find_app_run(file.app)(request);
  } catch (const std::exception& error) {
    throw std::invalid_argument(fmt::format("{}: {} refuses the study's settings ({}): {}",
                                            file.source, file.app,
                                            fmt::join(request.options.sets, " "), error.what()));
  }
}

/// Intermediate values are greedy-check mean returns, better higher whatever
/// the objective's direction (a study may minimise checks.steps_to_solve).
constexpr Direction kCheckDirection = Direction::kMaximize;

std::unique_ptr<rl::study::Sampler> make_sampler(const std::string& name) {
  if (name == "grid") return std::make_unique<rl::study::GridSampler>();
  if (name == "random") return std::make_unique<rl::study::RandomSampler>();
  rl::study::TpeOptions options;
  options.intermediate_direction = kCheckDirection;
  return std::make_unique<rl::study::TpeSampler>(options);
}

std::unique_ptr<rl::study::Pruner> make_pruner(const std::string& name) {
  if (name == "median") return std::make_unique<rl::study::MedianPruner>();
  if (name == "successive_halving") return std::make_unique<rl::study::SuccessiveHalvingPruner>();
  return nullptr;
}

std::vector<Trial> plain(const std::vector<StoredTrial>& stored) {
  std::vector<Trial> trials;
  for (const auto& t : stored) trials.push_back(t.trial);
  return trials;
}

std::string storage_url(const StudyOptions& options) {
  return options.storage.empty() ? (options.out / "study.db").string() : options.storage;
}

/// How a trial's runs ended: its end state and value, or interrupted (Ctrl-C),
/// its runs left to resume.
struct TrialOutcome {
  TrialState state = TrialState::kFail;
  std::optional<double> value;
  bool interrupted = false;
};

/// Trains one trial's runs, or the rest of a resumed trial's (a seed whose run
/// finished is read back, an interrupted one resumed). A new trial's folder
/// was emptied when it started.
TrialOutcome run_trial(const StudyFile& file, const StudyOptions& options,
                       rl::study::StudyStorage& storage, int study_id, const StoredTrial& stored,
                       rl::study::Pruner* pruner) {
  Trial trial = stored.trial;
  std::vector<double> values;
  for (int k = 0; k < file.seeds_per_trial; ++k) {
    if (interrupt_requested()) return {TrialState::kRunning, std::nullopt, true};
    RunRequest request = request_for(file, trial.params);
    request.options.seed = static_cast<std::uint64_t>(trial.number) *
                               static_cast<std::uint64_t>(file.seeds_per_trial) +
                           static_cast<std::uint64_t>(k);
    const auto run_dir =
        options.out / "trials" / std::to_string(trial.number) / fmt::format("seed_{}", k);
    request.options.out = run_dir.string();
    if (k == 0 && pruner) {
      // The first seed's checks are the trial's intermediate values, one step
      // per check; a resumed run goes on from its checkpoint's last check (a
      // run started again reports its steps again, which keeps the first).
      const bool resumed = stored.resumed && resumable_run(run_dir);
      request.callbacks.on_check = [&, step = resumed ? trial.last_step().value_or(0) : 0](
                                       double mean, std::int64_t) mutable {
        ++step;
        // A run started again reaches steps decided before its interrupt (to go on).
        if (trial.intermediate_values.count(step) > 0) return true;
        storage.report(stored.id, step, mean);
        trial.intermediate_values.emplace(step, mean);
        return !pruner->should_prune(trial, plain(storage.trials(study_id)), kCheckDirection);
      };
    }
    const nlohmann::json summary =
        stored.resumed ? run_or_resume(file.app, request) : find_app_run(file.app)(request);
    if (summary.value("interrupted", false)) return {TrialState::kRunning, std::nullopt, true};
    if (summary.value("pruned", false)) {
      // A pruned trial's value is its last check's return (Optuna's rule) only
      // when that is in the objective's terms; else it has none (NaN is stored
      // as no value).
      return {TrialState::kPruned, file.direction == kCheckDirection
                                       ? std::nullopt
                                       : std::optional<double>(std::nan(""))};
    }
    values.push_back(summary_number(summary, file.objective));
  }
  const double value = values.size() >= 4 ? interquartile_mean(values) : mean_std(values).mean;
  if (!std::isfinite(value)) return {TrialState::kFail, std::nullopt};
  return {TrialState::kComplete, value};
}

/// The study's progress as every worker sees it: "[12/50 done, 4 pruned, best
/// 0.74, ~3m10s left]". Time left is the study's pace so far (the workers
/// together) applied to the trials still to run.
std::string progress_line(const StudyFile& file, const std::vector<StoredTrial>& trials) {
  int done = 0, pruned = 0;
  std::optional<double> best;
  double first_start = 0, last_finish = 0;
  for (const auto& t : trials) {
    const bool finished =
        t.trial.state == TrialState::kComplete || t.trial.state == TrialState::kPruned;
    done += finished;
    pruned += t.trial.state == TrialState::kPruned;
    if (t.trial.state == TrialState::kComplete && t.trial.value &&
        (!best || rl::study::is_better(*t.trial.value, *best, file.direction))) {
      best = t.trial.value;
    }
    if (first_start == 0 || t.started < first_start) first_start = t.started;
    if (finished) last_finish = std::max(last_finish, t.finished);
  }
  std::string left;
  if (done > 0 && done < file.trials && last_finish > first_start) {
    const double seconds = (last_finish - first_start) / done * (file.trials - done);
    left = seconds >= 60 ? fmt::format(", ~{}m{:02}s left", static_cast<int>(seconds) / 60,
                                       static_cast<int>(seconds) % 60)
                         : fmt::format(", ~{}s left", static_cast<int>(std::ceil(seconds)));
  }
  return fmt::format("[{}/{} done, {} pruned, best {}{}]", done, file.trials, pruned,
                     best ? fmt::format("{:.4g}", *best) : "none yet", left);
}

/// One worker: takes trials until the budget is reached.
void work(const StudyFile& file, const StudyOptions& options, int worker) {
  const std::string url = storage_url(options);
  const auto storage = rl::study::open_storage(url);
  const int study_id = storage->open_study(file.name, file.direction, file.spec());
  const auto sampler = make_sampler(file.sampler);
  const auto pruner = make_pruner(file.pruner);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::string name = fmt::format("{}:{}", host, getpid());
  while (!interrupt_requested()) {
    for (int number : storage->fail_stale_trials(study_id, options.stale_after_seconds)) {
      if (!options.quiet)
        fmt::print("worker {}: trial {} went stale: failed, retried\n", worker, number);
    }
    // A paused trial is resumed before any is sampled: its grid point is not taken.
    std::vector<Trial> history;
    for (const auto& t : storage->trials(study_id)) {
      if (!t.paused) history.push_back(t.trial);
    }
    if (sampler->exhausted(file.params, history)) break;
    const auto started =
        storage->start_trial(study_id, name, file.trials, [&](const std::vector<Trial>& trials) {
          // The sampler's draws depend only on the seed and the trial's place.
          Rng rng(derive_seed(file.seed, fmt::format("trial {}", trials.size())));
          return sampler->sample(file.params, trials, file.direction, rng);
        });
    if (!started) break;
    const auto trial_dir = options.out / "trials" / std::to_string(started->trial.number);
    // A new trial owns its folder: what another study left there under the
    // same number is not this trial's (a resumed trial's is).
    if (!started->resumed) std::filesystem::remove_all(trial_dir);
    storage->set_run_dir(started->id, trial_dir.string());
    TrialOutcome outcome;
    // Another worker failed the trial as stale while this one ran it (this
    // machine slept, or its heartbeat could not reach the storage): its retry
    // runs elsewhere, so what this worker found is dropped.
    bool lost = false;
    std::string heartbeat_error;
    {
      // Four beats per stale period: one late beat does not fail a live trial.
      rl::study::Heartbeat heartbeat(url, started->id, options.stale_after_seconds / 4);
      try {
        outcome = run_trial(file, options, *storage, study_id, *started, pruner.get());
      } catch (const rl::study::TrialNotRunning&) {
        lost = true;
      } catch (const std::exception& error) {
        fmt::print(stderr, "worker {}: trial {} failed: {}\n", worker, started->trial.number,
                   error.what());
      }
      lost = lost || heartbeat.lost();
      heartbeat_error = heartbeat.last_error();
    }
    if (!lost) {
      try {
        // An interrupted trial's runs are checkpointed: the next start_trial,
        // here or in another worker, resumes it under its own number.
        if (outcome.interrupted) {
          storage->pause(started->id);
        } else {
          storage->finish(started->id, outcome.state, outcome.value);
        }
      } catch (const rl::study::TrialNotRunning&) {
        lost = true;
      }
    }
    if (lost) {
      fmt::print(stderr,
                 "worker {}: trial {} was failed as stale by another worker while this one ran "
                 "it{}; its retry runs there, and this result is dropped\n",
                 worker, started->trial.number,
                 heartbeat_error.empty()
                     ? ""
                     : fmt::format(" (its heartbeat failed: {})", heartbeat_error));
      if (outcome.interrupted) break;
      continue;
    }
    if (outcome.interrupted) {
      if (!options.quiet) {
        fmt::print("worker {}: trial {} interrupted: paused, to be resumed\n", worker,
                   started->trial.number);
        std::fflush(stdout);
      }
      break;
    }
    const TrialState state = outcome.state;
    const std::optional<double> value = outcome.value;
    if (!options.quiet) {
      fmt::print("worker {}: trial {} {}{} {} {}\n", worker, started->trial.number,
                 rl::study::to_string(state),
                 value && !std::isnan(*value) ? fmt::format(" {:.4g}", *value) : "",
                 progress_line(file, storage->trials(study_id)),
                 fmt::join(rl::study::set_arguments(started->trial.params), " "));
      std::fflush(stdout);
    }
  }
}

/// Seeds no trial used: a trial's runs take number * seeds_per_trial + k.
constexpr std::uint64_t kFreshSeedBase = 1'000'000;

/// The study's final word: its best configuration (best_config.yaml) and its
/// starting point (the study file's config and sets, without the parameters)
/// re-run on seeds no trial used. A study only wins if its best holds there.
std::optional<nlohmann::json> fresh_seed_verdict(const StudyFile& file,
                                                 const StudyOptions& options) {
  const int seeds = file.fresh_seeds;
  const auto dir = options.out / "fresh_seeds";
  auto run_dir = [&](bool is_best, int i) {
    return dir / (is_best ? "best" : "baseline") / fmt::format("seed_{}", kFreshSeedBase + i);
  };
  run_in_workers(options.workers, 2 * seeds, [&](int job) {
    if (interrupt_requested()) return;
    const bool is_best = job % 2 == 0;
    const int i = job / 2;
    RunRequest request = request_for(file, {});
    if (is_best) {
      request.options.config = (options.out / "best_config.yaml").string();
      request.options.sets.clear();  // best_config.yaml holds them
      request.options.kw.clear();
    }
    request.options.seed = kFreshSeedBase + static_cast<std::uint64_t>(i);
    request.options.out = run_dir(is_best, i).string();
    run_or_resume(file.app, request);  // a resumed study's finished runs are read back
  });
  if (interrupt_requested()) return std::nullopt;
  std::vector<nlohmann::json> best_summaries, baseline_summaries;
  for (int i = 0; i < seeds; ++i) {
    for (bool is_best : {true, false}) {
      (is_best ? best_summaries : baseline_summaries)
          .push_back(nlohmann::json::parse(read_text_file(run_dir(is_best, i) / "summary.json")));
    }
  }
  auto values_of = [](const std::vector<nlohmann::json>& summaries, const std::string& key) {
    std::vector<double> values;
    for (const auto& summary : summaries) values.push_back(summary_number(summary, key));
    return values;
  };
  const auto best_values = values_of(best_summaries, file.objective);
  const auto baseline_values = values_of(baseline_summaries, file.objective);
  // "Better" as the direction says: a minimised objective is compared negated.
  const double sign = file.direction == Direction::kMaximize ? 1.0 : -1.0;
  std::vector<double> best_signed, baseline_signed;
  for (double v : best_values) best_signed.push_back(sign * v);
  for (double v : baseline_values) baseline_signed.push_back(sign * v);
  Rng rng(derive_seed(file.seed, "fresh seeds bootstrap"));
  const Interval best_iqm = iqm_interval({best_values}, rng);
  const Interval baseline_iqm = iqm_interval({baseline_values}, rng);
  const Interval beats = probability_of_improvement_interval({best_signed}, {baseline_signed}, rng);
  // The other keys the study file asks for, side by side (no verdict: the
  // objective alone decides).
  nlohmann::json reported = nlohmann::json::object();
  for (const auto& key : file.report) {
    nlohmann::json sides;
    for (const auto& [side, summaries] :
         {std::pair{"best", &best_summaries}, std::pair{"baseline", &baseline_summaries}}) {
      const auto values = values_of(*summaries, key);
      const Interval iqm = iqm_interval({values}, rng);
      sides[side] = {{"values", values},
                     {"median", median(values)},
                     {"iqm", iqm.estimate},
                     {"iqm_ci", {iqm.low, iqm.high}}};
    }
    reported[key] = sides;
  }
  const bool holds = beats.low > 0.5;
  const std::string words = fmt::format(
      "On {} fresh seeds, {} IQM: the study's best {:.4g} [{:.4g}, {:.4g}], its starting config "
      "{:.4g} [{:.4g}, {:.4g}]; the probability that the best does better on a fresh seed is "
      "{:.2f} [{:.2f}, {:.2f}]: {}",
      seeds, file.objective, best_iqm.estimate, best_iqm.low, best_iqm.high, baseline_iqm.estimate,
      baseline_iqm.low, baseline_iqm.high, beats.estimate, beats.low, beats.high,
      holds              ? "the study's best holds."
      : beats.high < 0.5 ? "the study's best does NOT hold: its starting config is better, and the "
                           "study's value was luck on its own seeds."
                         : "the study's best does not clearly beat its starting config (the "
                           "interval covers 0.5): it may be luck on its own seeds.");
  return nlohmann::json{{"seeds", seeds},
                        {"first_seed", kFreshSeedBase},
                        {"best_values", best_values},
                        {"baseline_values", baseline_values},
                        {"best_iqm", best_iqm.estimate},
                        {"best_iqm_ci", {best_iqm.low, best_iqm.high}},
                        {"baseline_iqm", baseline_iqm.estimate},
                        {"baseline_iqm_ci", {baseline_iqm.low, baseline_iqm.high}},
                        {"probability_best_is_better", beats.estimate},
                        {"probability_best_is_better_ci", {beats.low, beats.high}},
                        {"best_median", median(best_values)},
                        {"baseline_median", median(baseline_values)},
                        {"holds", holds},
                        {"finding", words},
                        {"report", reported}};
}

/// A study stopped by Ctrl-C or SIGTERM: its trials are paused in the storage
/// and their runs checkpointed; the same command goes on from there. No
/// summary.json: that is only ever a finished study's.
nlohmann::json interrupted_study(const StudyOptions& options) {
  if (!options.quiet) {
    fmt::print(
        "hyperparameter_study: interrupted; the trials in progress are paused and their runs "
        "checkpointed: run the same command again to go on\n");
  }
  return {{"app", "hyperparameter_study"}, {"mode", "study"}, {"interrupted", true}};
}

}  // namespace

void check_study(const StudyFile& file) {
  find_app_run(file.app);  // throws naming the known apps
  const auto low = dry_run(file, corner(file, false));
  dry_run(file, corner(file, true));
  const auto objectives = low.at("objectives").get<std::vector<std::string>>();
  for (const auto& [field, key] : [&] {
         std::vector<std::pair<std::string, std::string>> keys{{"objective", file.objective}};
         for (const auto& k : file.report) keys.emplace_back("report", k);
         return keys;
       }()) {
    if (std::find(objectives.begin(), objectives.end(), key) == objectives.end()) {
      throw std::invalid_argument(fmt::format("{}: {}: {}'s summary has no number '{}'; it has {}",
                                              file.source, field, file.app, key,
                                              fmt::join(objectives, ", ")));
    }
  }
  if (file.pruner != "none") {
    const YAML::Node config = YAML::Load(low.at("config").get<std::string>());
    const auto check = config["check"];
    const bool periodic = check && check["episodes"] && check["episodes"].as<int>() > 0 &&
                          check["every"] && check["every"].as<long long>() > 0;
    if (!periodic) {
      throw std::invalid_argument(fmt::format(
          "{}: pruner: {} needs periodic greedy checks, whose results are the intermediate "
          "values: give the app check.episodes and check.every (e.g. sets: [check.episodes=10, "
          "check.every=5000])",
          file.source, file.pruner));
    }
  }
}

nlohmann::json run_study_mode(const StudyOptions& options) {
  const StudyFile file = rl::study::load_study_file(options.study_file);
  check_study(file);
  std::filesystem::create_directories(options.out);
  {  // create the study before the workers join it (a storage opened here stays out of the forks)
    const auto storage = rl::study::open_storage(storage_url(options));
    storage->open_study(file.name, file.direction, file.spec());
  }
  if (!options.quiet) {
    fmt::print(
        "hyperparameter_study: study {} ({} on {}, {} trials, {} sampler, {} pruner) on {} "
        "worker(s)\n",
        file.name, file.objective, file.app, file.trials, file.sampler, file.pruner,
        options.workers);
    std::fflush(stdout);
  }
  // A lost worker does not lose the study: the others finish it, and what is
  // stored is written out before the loss is reported.
  std::string lost_workers;
  try {
    run_in_workers(options.workers, options.workers,
                   [&](int worker) { work(file, options, worker); });
  } catch (const std::runtime_error& error) {
    lost_workers = error.what();
  }
  if (interrupt_requested()) return interrupted_study(options);

  const auto storage = rl::study::open_storage(storage_url(options));
  const int study_id = storage->open_study(file.name, file.direction, file.spec());
  const auto trials = storage->trials(study_id);
  std::vector<std::string> columns{"number", "state", "value"};
  for (const auto& [key, param] : file.params) columns.push_back(key);
  columns.push_back("seconds");
  // trials.csv holds text (states, choices): written by hand, atomically.
  std::string csv = fmt::format("{}\n", fmt::join(columns, ","));
  int complete = 0, pruned = 0, failed = 0;
  const StoredTrial* best = nullptr;
  double first_start = 0, last_end = 0;
  for (const auto& t : trials) {
    const auto& trial = t.trial;
    complete += trial.state == TrialState::kComplete;
    pruned += trial.state == TrialState::kPruned;
    failed += trial.state == TrialState::kFail;
    if (trial.state == TrialState::kComplete && trial.value &&
        (!best || rl::study::is_better(*trial.value, *best->trial.value, file.direction))) {
      best = &t;
    }
    first_start = first_start == 0 ? t.started : std::min(first_start, t.started);
    last_end = std::max(last_end, t.finished);
    std::vector<std::string> row{std::to_string(trial.number), rl::study::to_string(trial.state),
                                 trial.value ? fmt::format("{}", *trial.value) : ""};
    for (const auto& [key, param] : file.params) {
      row.push_back(trial.params.count(key) ? rl::study::format_value(trial.params.at(key)) : "");
    }
    row.push_back(t.finished > 0 ? fmt::format("{:.3f}", t.finished - t.started) : "");
    csv += fmt::format("{}\n", fmt::join(row, ","));
  }
  write_file_atomically(options.out / "trials.csv", csv);
  nlohmann::json summary{{"app", "hyperparameter_study"},
                         {"mode", "study"},
                         {"study", file.name},
                         {"objective", file.objective},
                         {"direction", rl::study::to_string(file.direction)},
                         {"n_trials", trials.size()},
                         {"n_complete", complete},
                         {"n_pruned", pruned},
                         {"n_failed", failed},
                         {"study_seconds", last_end > first_start ? last_end - first_start : 0.0}};
  if (best) {
    summary["best_value"] = *best->trial.value;
    summary["best_params"] = best->trial.params;
    summary["best_trial"] = best->trial.number;
    write_file_atomically(options.out / "best_config.yaml",
                          dry_run(file, best->trial.params).at("config").get<std::string>());
    if (file.fresh_seeds > 0 && lost_workers.empty()) {
      const auto verdict = fresh_seed_verdict(file, options);
      if (!verdict) return interrupted_study(options);
      summary["fresh_seeds"] = *verdict;
    }
  } else {
    summary["best_value"] = nullptr;
    summary["best_params"] = nullptr;
  }
  write_json_file(options.out / "summary.json", summary);
  write_study_report(file, trials, summary, options.out);
  if (!options.quiet) {
    fmt::print("hyperparameter_study: {} trials: {} complete, {} pruned, {} failed\n",
               trials.size(), complete, pruned, failed);
    if (best) {
      fmt::print("  best {} {:.6g} (trial {}): {}\n  best_config.yaml runs it: {} --config {}\n",
                 file.objective, *best->trial.value, best->trial.number,
                 fmt::join(rl::study::set_arguments(best->trial.params), " "), file.app,
                 (options.out / "best_config.yaml").string());
    }
    if (summary.contains("fresh_seeds")) {
      fmt::print("  {}\n", summary["fresh_seeds"]["finding"].get<std::string>());
    }
    fmt::print("  results in {}\n", options.out.string());
  }
  if (!lost_workers.empty()) {
    throw std::runtime_error(lost_workers +
                             "; the study's files are written; run the command again to go on");
  }
  return summary;
}

}  // namespace rl::app::study
