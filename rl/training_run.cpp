#include "rl/training_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "rl/config.hpp"
#include "rl/files.hpp"
#include "rl/interrupt.hpp"
#include "rl/non_finite.hpp"
#include "rl/plot.hpp"
#include "rl/progress.hpp"
#include "rl/random.hpp"
#include "rl/run_record.hpp"
#include "rl/stats.hpp"
#include "rl/tensorboard.hpp"

namespace rl {

void TrainingRunConfig::bind(Config& config) {
  config.bind("eval_episodes", &eval_episodes, "evaluation episodes of the saved policy");
  config.bind("checkpoint_every", &checkpoint_every,
              "env steps between checkpoints (0 = none); --resume continues from the last");
  config.bind("log_every", &log_every,
              "progress rows every this many env steps (episodes where the run counts "
              "episodes; 0 = a row every update)");
  config.bind("stop_window", &stop_window,
              "stop when the mean of this many training returns reaches stop_mean_return "
              "(0 = off)");
  config.bind("stop_mean_return", &stop_mean_return, "see stop_window");
  config.bind("stop_every", &stop_every, "training episodes between looks at that mean");
  config.bind("episode_limit", &episode_limit,
              "stop after this many training episodes (0 = only the budget counts)");
  check.bind(config);
}

void TrainingRunConfig::validate() const {
  if (eval_episodes < 1) throw std::invalid_argument("eval_episodes must be at least 1");
  if (checkpoint_every < 0) throw std::invalid_argument("checkpoint_every must be >= 0");
  if (log_every < 0) throw std::invalid_argument("log_every must be >= 0");
  if (stop_window < 0) throw std::invalid_argument("stop_window must be >= 0");
  if (stop_every < 1) throw std::invalid_argument("stop_every must be at least 1");
  if (episode_limit < 0) throw std::invalid_argument("episode_limit must be >= 0");
  check.validate();
}

TrainingRun::TrainingRun(RunSetup setup, TrainingRunConfig config, RunCallbacks callbacks)
    : setup_(std::move(setup)), config_(std::move(config)), callbacks_(std::move(callbacks)) {
  config_.validate();
}

namespace {
/// What to try when an env hands out a NaN or an infinity.
constexpr const char* kNonFiniteEnvAdvice =
    "Look for a division by zero, or a simulation that blew up, in the env.";
}  // namespace

nlohmann::json TrainingRun::train(Trainee& trainee) {
  const auto& dir = setup_.run_dir;
  const auto checkpoint_dir = dir / "checkpoint";
  std::vector<std::string> columns{"env_steps", "episodes", "mean_return_100"};
  for (const auto& metric : trainee.metrics()) columns.push_back(metric.column);
  columns.insert(columns.end(), {"updates", "seconds"});
  progress_.emplace(dir / "progress.csv", columns);
  CsvLog& progress = *progress_;
  report_warnings_as_they_come();
  rules_ = trainee.diagnostic_rules();
  for (auto& rule : run_rules(target(), &returns_, &end_steps_)) rules_.push_back(std::move(rule));
  GreedyChecks checks(config_.check);
  std::uint64_t seed = setup_.seed;
  double seconds_before = 0;
  std::int64_t next_log = config_.log_every;

  // An interrupted run's summary so far: summary.json is only ever a finished
  // run's, which is how the study, the walk-forward and the workshop tell a
  // finished run from one to resume. A run that goes on (resumed, or started
  // again in its folder) is no longer interrupted, and one started again is
  // not finished.
  const auto interrupted_file = dir / "interrupted.json";
  std::filesystem::remove(interrupted_file);
  if (!setup_.resuming) std::filesystem::remove(dir / "summary.json");
  if (setup_.resuming) {
    trainee.load_checkpoint(checkpoint_dir);
    const auto record = RunRecord::load(checkpoint_dir);
    seed = record.seed;
    returns_ = record.episode_returns;
    end_steps_ = record.episode_end_steps;
    checks.load_json(record.checks);
    for (const auto& row : record.progress) {
      progress.add_row(row);
      observe_row(row);  // the rules see the whole run, not only its resumed part
    }
    // The event file goes on from where the checkpoint left it (the warnings
    // of the rows above are in it); a checkpoint without one starts a new file.
    const auto events = record.extra.value("tensorboard", nlohmann::json::object());
    if (events.contains("file")) {
      tensorboard_.emplace(
          dir / "tensorboard" /
              std::filesystem::path(events.at("file").get<std::string>()).filename(),
          events.at("bytes").get<std::uint64_t>());
    }
    seconds_before = record.train_seconds;
    next_log = record.extra.value("next_log", next_log);
    trainee.load_state(record.extra.value("trainee", nlohmann::json::object()));
    trainee.load_best(checkpoint_dir);
  } else {
    trainee.begin(derive_seed(seed, "env"));
  }
  setup_.seed = seed;
  if (!tensorboard_) {
    // A run started again in its folder replaces its events, as its other files.
    if (!setup_.resuming) std::filesystem::remove_all(dir / "tensorboard");
    tensorboard_.emplace(dir / "tensorboard");
  }
  TensorBoardWriter& tensorboard = *tensorboard_;

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return seconds_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::int64_t checked_at = -1;  // budget used at the last check
  auto run_check = [&] {
    checked_at = trainee.budget_used();
    Evaluation check;
    try {
      check = trainee.greedy_check(config_.check.episodes, checks.next_seed(seed));
    } catch (const NonFiniteStep& bad) {  // the check's own envs
      stop_for_non_finite(bad.quantity() + " of a greedy check", bad.value(), trainee.env_steps(),
                          checks.count() > 0, kNonFiniteEnvAdvice);
      return;
    }
    if (checks.record(check, trainee.env_steps(), elapsed())) trainee.keep_best();
    if (callbacks_.on_check &&
        !callbacks_.on_check(mean_std(check.returns).mean, trainee.env_steps())) {
      pruned_ = true;
    }
  };
  // The stop rule looks at the training mean each time stop_every more episodes
  // have ended (a resumed run has as many behind it).
  auto stop_rule_due = [&, next = std::int64_t{0}]() mutable {
    if (next == 0)
      next = (static_cast<std::int64_t>(returns_.size()) / config_.stop_every + 1) *
             config_.stop_every;
    if (static_cast<std::int64_t>(returns_.size()) < next) return false;
    next =
        (static_cast<std::int64_t>(returns_.size()) / config_.stop_every + 1) * config_.stop_every;
    return true;
  };
  bool stop_mean_reached = false;
  auto reached_stop_mean = [&] {
    return config_.stop_window > 0 && static_cast<int>(returns_.size()) >= config_.stop_window &&
           trailing_mean(returns_, config_.stop_window) >= config_.stop_mean_return;
  };
  auto episodes_left = [&] {
    return config_.episode_limit == 0 ||
           static_cast<std::int64_t>(returns_.size()) < config_.episode_limit;
  };
  // The run's part of a checkpoint, beside the trainee's.
  auto save_run_state = [&](const std::filesystem::path& folder) {
    RunRecord{seed,
              returns_,
              end_steps_,
              checks.to_json(),
              progress.rows(),
              elapsed(),
              {{"next_log", next_log},
               {"trainee", trainee.state()},
               {"tensorboard",
                {{"file", tensorboard.path().filename().string()},
                 {"bytes", tensorboard.bytes_written()}}}}}
        .save(folder);
    trainee.save_best(folder);
  };
  std::int64_t next_checkpoint =
      config_.checkpoint_every > 0
          ? (trainee.env_steps() / config_.checkpoint_every + 1) * config_.checkpoint_every
          : -1;

  std::optional<ProgressLine> line;
  if (!setup_.quiet) line.emplace(setup_.app, trainee.budget(), trainee.budget_unit());
  // check.every: checks at whole multiples of it, counted in the budget's unit.
  const std::int64_t every = checks.enabled() ? config_.check.every : 0;
  std::int64_t next_every = every > 0 ? (trainee.budget_used() / every + 1) * every : -1;
  // The policy to ship should the very first updates go non-finite, before any
  // row keeps one: the initial (or the resumed) one. Once, so outside the time
  // budget of keep_finite_policy(), which still keeps at the first row.
  if (checks.count() == 0) {
    trainee.keep_best();
    last_good_step_ = trainee.env_steps();
  }
  while (trainee.budget_used() < trainee.budget() && episodes_left() && !checks.stops_training() &&
         !stop_mean_reached && !pruned_ && !non_finite_) {
    if (interrupt_requested()) {
      // Ctrl-C or SIGTERM: keep the work. A checkpoint at this very step, then
      // the summary so far; --resume continues as if nothing had happened.
      progress.flush();
      tensorboard.flush();
      const bool resumable = setup_.resumable && trainee.keeps_checkpoints();
      if (resumable) trainee.save_checkpoint(checkpoint_dir, save_run_state);
      const nlohmann::json summary{{"app", setup_.app},
                                   {"interrupted", true},
                                   {"resumable", resumable},
                                   {"stopped", true},
                                   {"env_steps", trainee.env_steps()},
                                   {"episodes", returns_.size()},
                                   {"train_mean_return_100", trailing_mean(returns_, 100)},
                                   {"train_seconds", elapsed()},
                                   {"checks", checks.to_json()}};
      write_json_file(interrupted_file, summary);
      if (!setup_.quiet && resumable) {
        fmt::print(
            "{}: interrupted after {} env steps, checkpoint saved; continue with --resume {}\n",
            setup_.app, trainee.env_steps(), dir.string());
      } else if (!setup_.quiet) {
        fmt::print(
            "{}: interrupted after {} env steps; this run keeps no checkpoints: run it "
            "again\n",
            setup_.app, trainee.env_steps());
      }
      return summary;
    }
    if (setup_.stop_after > 0 && trainee.env_steps() >= setup_.stop_after) {
      if (!setup_.quiet) {
        fmt::print("{}: stopped after {} env steps as asked; continue with --resume {}\n",
                   setup_.app, trainee.env_steps(), dir.string());
      }
      return {{"stopped", true}, {"env_steps", trainee.env_steps()}};  // like a kill
    }
    try {
      trainee.advance();
    } catch (const NonFiniteStep& bad) {  // from the envs: nothing after it can be trusted
      stop_for_non_finite(bad.quantity(), bad.value(), bad.env_step(), checks.count() > 0,
                          kNonFiniteEnvAdvice);
      break;
    }
    const std::int64_t steps = trainee.env_steps();
    const int window = config_.check.trigger_window;
    auto check_if_due = [&] {
      if (static_cast<int>(returns_.size()) >= window &&
          checks.due(trailing_mean(returns_, window), steps)) {
        run_check();
      }
    };
    for (const auto& episode : trainee.finished_episodes()) {
      returns_.push_back(episode.episode_return);
      end_steps_.push_back(static_cast<double>(steps));
      tensorboard.add_scalar("charts/episodic_return", episode.episode_return, steps);
      if (trainee.checks_each_episode()) check_if_due();
    }
    if (stop_rule_due()) stop_mean_reached = reached_stop_mean();
    const double recent = trailing_mean(returns_, 100);
    // An update gone non-finite gets its row now, which stops the run at its step.
    const bool row_due = config_.log_every == 0 || trainee.budget_used() >= next_log;
    if (row_due || !trainee.updates_finite()) {
      if (row_due && config_.log_every > 0) next_log += config_.log_every;
      const double seconds = elapsed();
      std::vector<double> row{double(steps), double(returns_.size()), recent};
      const auto metrics = trainee.metrics();
      for (const auto& metric : metrics) {
        row.push_back(metric.value);
        if (!metric.tag.empty()) tensorboard.add_scalar(metric.tag, metric.value, steps);
      }
      stop_if_not_finite(metrics, steps, checks.count() > 0);
      // Until a greedy check keeps the best policy, a finite one is kept.
      if (checks.count() == 0) keep_finite_policy(trainee, seconds);
      row.insert(row.end(), {double(trainee.updates()), seconds});
      progress.add_row(row);
      observe_row(row);
      trainee.start_interval();
      if (seconds > 0) tensorboard.add_scalar("charts/SPS", steps / seconds, steps);
    }
    if (line) line->update(trainee.budget_used(), steps, recent);
    if (!trainee.checks_each_episode()) check_if_due();
    if (every > 0 && trainee.budget_used() >= next_every) {
      next_every = (trainee.budget_used() / every + 1) * every;
      run_check();
    }
    // A non-finite step has ended the run: its numbers must not replace the last checkpoint.
    if (!non_finite_ && next_checkpoint > 0 && steps >= next_checkpoint) {
      next_checkpoint += config_.checkpoint_every;
      progress.flush();
      tensorboard.flush();
      trainee.save_checkpoint(checkpoint_dir, save_run_state);
    }
  }
  if (checks.enabled() && !checks.stops_training() && !pruned_ && !non_finite_) {
    // The final policy against the best checked one (unless just checked).
    if (checked_at != trainee.budget_used()) run_check();
    trainee.restore_best();
  }
  if (non_finite_) trainee.restore_best();  // the best checked, or the last finite, policy
  train_seconds_ = elapsed();
  stopped_early_ = trainee.budget_used() < trainee.budget();
  stopped_at_mean_ = stop_mean_reached;
  checks_ = checks.to_json();
  // What a study minimises: the cost of the first passing check. A run that
  // never passed counts all it spent, a lower bound of its true cost (censored).
  checks_["steps_to_solve"] = checks.solved() ? checks.solved_step() : trainee.env_steps();
  checks_["seconds_to_solve"] = checks.solved() ? checks.solved_seconds() : train_seconds_;
  if (line) line->finish(trainee.budget_used(), trainee.env_steps(), trailing_mean(returns_, 100));
  progress.flush();
  tensorboard.flush();
  const auto policy = dir / trainee.policy_file_name();
  trainee.export_policy(policy);
  return evaluate_and_report(trainee, policy, /*trained=*/true);
}

std::vector<std::string> TrainingRun::summary_keys() {
  return {"eval_mean_return",
          "eval_std_return",
          "eval_terminated_share",
          "env_steps",
          "updates",
          "train_seconds",
          "steps_per_s",
          "episodes",
          "train_mean_return_100",
          "checks.count",
          "checks.best_mean",
          "checks.best_step",
          "checks.steps_to_solve",
          "checks.seconds_to_solve"};
}

nlohmann::json TrainingRun::evaluate_only(Trainee& trainee, const std::filesystem::path& policy) {
  return evaluate_and_report(trainee, policy, /*trained=*/false);
}

nlohmann::json TrainingRun::evaluate_and_report(Trainee& trainee,
                                                const std::filesystem::path& policy, bool trained) {
  std::optional<VideoRecording> recording;
  if (setup_.video_episodes > 0) {
    recording = VideoRecording{setup_.run_dir / "videos", "evaluation", setup_.video_episodes};
  }
  trainee.film_evaluations(recording);
  const auto evaluation = trainee.evaluate_policy_file(policy, config_.eval_episodes,
                                                       derive_seed(setup_.seed, "evaluation"));
  trainee.film_evaluations(std::nullopt);
  const MeanStd eval_return = mean_std(evaluation.returns);
  const double terminated_share =
      static_cast<double>(
          std::count(evaluation.terminated.begin(), evaluation.terminated.end(), std::uint8_t{1})) /
      std::max<std::size_t>(evaluation.terminated.size(), 1);

  Diagnostics& diagnostics = diagnostics_;
  if (!trained) report_warnings_as_they_come();
  const RunFacts facts{trained, eval_return.mean, trailing_mean(returns_, 20),
                       trained ? trainee.env_steps() : 0};
  if (trained) {
    const RunOutcome outcome{trainee.env_steps(), eval_return.mean, facts.train_recent_mean,
                             !stopped_early_ && !non_finite_};
    for (auto& rule : rules_) rule->conclude(outcome, diagnostics);
  }
  trainee.diagnose(diagnostics, facts);
  nlohmann::json videos = nlohmann::json::array();
  if (recording) {
    videos = recording->record->relative_to(setup_.run_dir);
    if (videos.empty()) {
      diagnostics.warn("no_video", recording->record->failure.empty()
                                       ? "--video filmed nothing: this trainee's "
                                         "evaluate_policy_file() does not play its env through "
                                         "Trainee::filmed()."
                                       : "--video filmed nothing: " + recording->record->failure);
    }
  }
  if (trained) {
    // "Far below": under half of a positive training mean, or half as much
    // again below a negative one.
    const double recent = facts.train_recent_mean;
    if (!returns_.empty() && eval_return.mean < recent - 0.5 * std::abs(recent)) {
      diagnostics.warn(
          "evaluation_below_training",
          fmt::format("the {} evaluation averages {:.1f}, far below the {:.1f} of the last "
                      "training episodes: the final policy is worse than what training "
                      "achieved. Anneal the learning rate (learning_rate.kind: linear) or keep "
                      "the best policy with greedy checks (check.episodes).",
                      setup_.evaluation_kind, eval_return.mean, recent));
    }
  }
  if (trained && setup_.returns_plot && setup_.plots) {
    const auto moving = moving_mean(returns_, static_cast<std::size_t>(setup_.plot_window));
    save_line_plot(setup_.run_dir / "returns.png",
                   {fmt::format("{}, seed {}", setup_.title, setup_.seed),
                    "env steps",
                    "episode return",
                    {{"episode return", end_steps_, returns_, {plot_colors::kLightBlue, 1}},
                     {fmt::format("moving average ({} episodes)", setup_.plot_window),
                      end_steps_,
                      moving,
                      {plot_colors::kRed, 2}}}});
  }
  nlohmann::json summary{
      {"app", setup_.app},
      {"seed", setup_.seed},
      {"eval_only", !trained},
      {"eval_mean_return", eval_return.mean},
      {"eval_std_return", eval_return.std},
      {"eval_episodes", config_.eval_episodes},
      {"eval_terminated_share", terminated_share},
      {"env_steps", trained ? trainee.env_steps() : 0},
      {"updates", trained ? trainee.updates() : 0},
      {"train_seconds", train_seconds_},
      {"steps_per_s", train_seconds_ > 0 ? trainee.env_steps() / train_seconds_ : 0.0},
      {"threads", setup_.threads},
      {"episodes", returns_.size()},
      {"train_mean_return_100", trailing_mean(returns_, 100)},
      {"stopped_early", trained && stopped_early_},
      {"stopped_at_train_mean", stopped_at_mean_},
      {"pruned", pruned_},
      {"resumed", setup_.resuming},
      {"checks", checks_},
      {"warnings", diagnostics.to_json()},
      {"videos", videos},
  };
  if (callbacks_.on_finish) {
    if (trained) {
      const RunHistory history{returns_, end_steps_, *progress_};
      callbacks_.on_finish(summary, &history);
    } else {
      callbacks_.on_finish(summary, nullptr);
    }
  }
  write_json_file(setup_.run_dir / "summary.json", summary);
  if (tensorboard_) tensorboard_->flush();  // with the warnings of the end as text
  if (!setup_.quiet) {
    fmt::print("{}, seed {}\n", setup_.title, setup_.seed);
    fmt::print("  {} evaluation {:.1f} +- {:.1f} over {} episodes\n", setup_.evaluation_kind,
               eval_return.mean, eval_return.std, config_.eval_episodes);
    if (trained) {
      fmt::print("  trained {} env steps ({} updates) in {:.2f} s on {} thread(s)\n",
                 trainee.env_steps(), trainee.updates(), train_seconds_, setup_.threads);
    }
    if (!videos.empty()) {
      fmt::print("  {} video(s) in {}\n", videos.size(), (setup_.run_dir / "videos").string());
    }
    fmt::print("  results in {}\n", setup_.run_dir.string());
  }
  return summary;
}

void TrainingRun::stop_if_not_finite(const std::vector<Metric>& metrics, std::int64_t steps,
                                     bool checked) {
  for (const auto& metric : metrics) {
    if (std::isfinite(metric.value)) continue;
    stop_for_non_finite(metric.column, metric.value, steps, checked,
                        "Lower learning_rate, clip the gradients (max_grad_norm), or scale the "
                        "reward down.");
    return;
  }
}

void TrainingRun::stop_for_non_finite(const std::string& quantity, double value, std::int64_t steps,
                                      bool checked, const std::string& advice) {
  if (non_finite_) return;
  non_finite_ = true;
  const std::string shipped = checked ? "the best checked policy is the one shipped"
                              : last_good_step_ >= 0
                                  ? fmt::format(
                                        "the policy of step {}, the last whose numbers "
                                        "were finite, is the one shipped",
                                        last_good_step_)
                                  : "no earlier policy was kept";
  diagnostics_.warn("non_finite",
                    fmt::format("{} became {} at step {}: training stopped there, since nothing "
                                "learned from it can be trusted ({}). {}",
                                quantity, value, steps, shipped, advice),
                    steps);
}

void TrainingRun::keep_finite_policy(Trainee& trainee, double seconds) {
  // At most once a hundredth of the budget, and for at most 1 % of the
  // training time: a copy of a large Q-table, kept as text, takes a tenth
  // of a second.
  if (non_finite_ || trainee.budget_used() < next_keep_ || keep_seconds_ > 0.01 * seconds) return;
  const auto start = std::chrono::steady_clock::now();
  trainee.keep_best();
  keep_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  last_good_step_ = trainee.env_steps();
  next_keep_ = trainee.budget_used() + std::max<std::int64_t>(1, trainee.budget() / 100);
}

void TrainingRun::report_warnings_as_they_come() {
  diagnostics_.on_warning([this](const Warning& warning) {
    if (!setup_.quiet) {
      const std::string at =
          warning.step >= 0 ? fmt::format(" (step {})", warning.step) : std::string();
      std::fflush(stdout);  // after the progress line so far
      fmt::print(stderr, "\n{}: warning{}: {}\n", setup_.app, at, warning.message);
    }
    if (tensorboard_) {
      tensorboard_->add_text("diagnostics/" + warning.code, warning.message,
                             std::max<std::int64_t>(warning.step, 0));
    }
  });
}

void TrainingRun::observe_row(const std::vector<double>& row) {
  // The best training episode ended by this row's step: rows come in the
  // order of their steps, and so do the episodes.
  const double steps = row.front();
  for (; scanned_ < returns_.size() && end_steps_[scanned_] <= steps; ++scanned_) {
    if (!(returns_[scanned_] <= best_return_)) best_return_ = returns_[scanned_];
  }
  const RunSample sample{&progress_->columns(), &row, best_return_};
  for (auto& rule : rules_) rule->observe(sample, diagnostics_);
}

double TrainingRun::target() const {
  // solved_return is the run's goal only where reaching it stops the run;
  // elsewhere it may be a bar no run reaches, so that every check runs.
  if (config_.check.episodes > 0 && config_.check.stop_when_solved) {
    return config_.check.solved_return;
  }
  if (config_.stop_window > 0) return config_.stop_mean_return;
  return std::nan("");
}

}  // namespace rl
