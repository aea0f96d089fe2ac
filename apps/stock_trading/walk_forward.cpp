#include "apps/stock_trading/walk_forward.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "agents/training/trainees.hpp"
#include "apps/stock_trading/position_policy.hpp"
#include "envs/registry.hpp"
#include "rl/files.hpp"

namespace rl::app::stock_trading {
namespace fs = std::filesystem;

namespace {

Date first_of_year(int year) { return parse_date(fmt::format("{:04d}-01-01", year)); }

/// The data file a run's keywords name (the shipped one by default).
std::string data_file(const Kwargs& kwargs) {
  const auto found = kwargs.find("data");
  return found == kwargs.end() || found->second.empty() ? default_market_data() : found->second;
}

/// Makes StockTrading-v0 envs with `kwargs`, on `Act` actions.
template <class Act>
EnvMaker<Act> trading_envs(const Kwargs& kwargs) {
  return [kwargs] { return make_env<Eigen::VectorXf, Act>("StockTrading-v0", kwargs); };
}

/// PPO on `actions` trained by `training`, its checks on the validation envs.
template <class Act>
nlohmann::json train_ppo(const RunConfig& config, const Space& actions, const Kwargs& train,
                         const Kwargs& validation, std::uint64_t seed, TrainingRun& training) {
  Ppo agent(StockTrading<int>::kFeatures, actions, config.ppo, seed);
  PolicyGradientTrainee<Act, RolloutAgent> trainee(agent, trading_envs<Act>(train), config.ppo_envs,
                                                   false);
  trainee.evaluate_on(trading_envs<Act>(validation));
  return training.train(trainee);
}

}  // namespace

std::unique_ptr<StockTrading<Eigen::VectorXf>> make_backtest_env(const Kwargs& kwargs) {
  Kwargs box = kwargs;
  box["positions"] = "box";
  return make_as<StockTrading<Eigen::VectorXf>>("StockTrading-v0", box);
}

std::vector<Fold> make_folds(const RunConfig& config, const MarketSeries& series) {
  const Date first = series.dates.front(), last = series.dates.back();
  // A boundary is the series' first date on or after 1 January of its year
  // (a daily file has no row on New Year's Day), so that one date ends a
  // period and starts the next.
  const auto boundary = [&](int year) {
    const auto at = std::lower_bound(series.dates.begin(), series.dates.end(), first_of_year(year));
    return at == series.dates.end() ? last : *at;
  };
  std::vector<Fold> folds;
  for (int year : config.test_years) {
    if (!(first_of_year(year) < last)) {
      throw std::invalid_argument(
          fmt::format("test_years: {} starts after the last date of {} ({})", year, series.source,
                      last.text()));
    }
    if (!(first < first_of_year(year - config.validation_years))) {
      throw std::invalid_argument(fmt::format(
          "test_years: {}'s validation period starts before the data ({})", year, first.text()));
    }
    Fold fold;
    fold.validation_start = boundary(year - config.validation_years);
    fold.test_start = boundary(year);
    fold.test_end = boundary(year + config.fold_years);
    // Training needs its window of periods after the features' year of history.
    const auto train_periods =
        std::count_if(series.dates.begin(), series.dates.end(),
                      [&](const Date& d) { return d < fold.validation_start; });
    if (train_periods < StockTrading<int>::kHistory + config.window + 1) {
      throw std::invalid_argument(fmt::format(
          "test_years: {} leaves {} periods of {} before its validation period ({}), fewer than "
          "the {} of history and one training window need",
          year, train_periods, series.source, fold.validation_start.text(),
          StockTrading<int>::kHistory + config.window + 1));
    }
    const bool cut_short = last < first_of_year(year + config.fold_years);
    fold.label = config.fold_years == 10 && year % 10 == 0 && !cut_short
                     ? fmt::format("{}s", year)
                     : fmt::format("{}-{}", year, fold.test_end.year);
    folds.push_back(fold);
  }
  return folds;
}

WalkForward::WalkForward(const RunConfig& config, fs::path run_dir, std::uint64_t seed, bool quiet)
    : config_(config),
      run_dir_(std::move(run_dir)),
      seed_(seed),
      quiet_(quiet),
      series_(load_market_csv(data_file(config.env_kwargs))) {}

Kwargs WalkForward::fold_kwargs(const std::optional<Date>& start, const Date& end, int window,
                                const std::string& positions) const {
  Kwargs kwargs = config_.env_kwargs;
  if (start) kwargs["start"] = start->text();
  kwargs["end"] = end.text();
  kwargs["window"] = std::to_string(window);
  kwargs["positions"] = positions;
  return kwargs;
}

Backtest WalkForward::play_test(const Fold& fold, const ObservationPolicy& policy,
                                std::uint64_t seed) const {
  const auto env = make_backtest_env(fold_kwargs(fold.test_start, fold.test_end, 0, "box"));
  return run_backtest(*env, policy, seed);
}

RecordedVideos WalkForward::film_last_test(const fs::path& positions_file,
                                           const fs::path& folder) const {
  if (results_.empty()) throw std::logic_error("film_last_test() before run()");
  const Fold& fold = results_.back().fold;
  VideoRecording recording{folder, "evaluation", 1};
  EpisodeRecorder recorder(recording);
  PositionPolicy policy(positions_file);
  const auto env = make_backtest_env(fold_kwargs(fold.test_start, fold.test_end, 0, "box"));
  run_backtest(
      *env, [&](const Eigen::VectorXf& obs) { return policy(obs); }, seed_, &recorder);
  recorder.close();
  return *recording.record;
}

std::optional<TrainedPolicy> WalkForward::train(const Fold& fold, const std::string& algo,
                                                std::uint64_t seed, std::int64_t stop_after) {
  const fs::path dir = run_dir_ / "folds" / fold.label / algo / fmt::format("seed-{}", seed);
  const std::string positions = algo == "dqn" ? "discrete" : config_.ppo_positions;
  const Kwargs train_kwargs =
      fold_kwargs(std::nullopt, fold.validation_start, config_.window, positions);
  const Kwargs validation_kwargs =
      fold_kwargs(fold.validation_start, fold.test_start, 0, positions);

  nlohmann::json summary;
  if (fs::exists(dir / "summary.json")) {
    summary = nlohmann::json::parse(read_text_file(dir / "summary.json"));
    // A run killed between its summary and its position policy: make the latter.
    if (!fs::exists(dir / "positions.pt")) {
      export_position_policy(dir / "policy.pt", positions == "discrete", dir / "positions.pt");
    }
  } else {
    RunSetup setup;
    setup.app = "stock_trading";
    setup.title = fmt::format("StockTrading-v0 {} {}", algo, fold.label);
    setup.run_dir = dir;
    setup.seed = seed;
    setup.resuming = fs::exists(dir / "checkpoint");
    setup.stop_after = stop_after;
    setup.quiet = true;
    setup.plots = false;
    setup.threads = config_.threads;
    setup.evaluation_kind = algo == "dqn" ? "greedy" : "deterministic";
    fs::create_directories(dir);
    TrainingRun training(setup, config_.run);
    const auto started = std::chrono::steady_clock::now();
    if (algo == "dqn") {
      Dqn agent(StockTrading<int>::kFeatures, 3, config_.dqn, seed);
      DqnTrainee trainee(agent, trading_envs<int>(train_kwargs), config_.dqn_envs);
      trainee.evaluate_on(trading_envs<int>(validation_kwargs));
      summary = training.train(trainee);
    } else if (positions == "discrete") {
      summary =
          train_ppo<int>(config_, Discrete(3), train_kwargs, validation_kwargs, seed, training);
    } else {
      summary = train_ppo<Eigen::VectorXf>(config_, Box(1, 0.0f, 1.0f), train_kwargs,
                                           validation_kwargs, seed, training);
    }
    if (summary.value("stopped", false)) return std::nullopt;
    export_position_policy(dir / "policy.pt", positions == "discrete", dir / "positions.pt");
    if (!quiet_) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::fprintf(stderr, "stock_trading: %s %s seed %llu: validation log growth %+.3f (%.1f s)\n",
                   fold.label.c_str(), algo.c_str(), static_cast<unsigned long long>(seed),
                   summary.at("eval_mean_return").get<double>(), seconds);
    }
  }
  TrainedPolicy trained;
  trained.algo = algo;
  trained.seed = seed;
  trained.validation_log_growth = summary.at("eval_mean_return").get<double>();
  trained.positions_file = dir / "positions.pt";
  trained.env_steps = summary.at("env_steps").get<std::int64_t>();
  trained.train_seconds = summary.at("train_seconds").get<double>();
  PositionPolicy policy(trained.positions_file);
  trained.test = play_test(
      fold, [&](const Eigen::VectorXf& obs) { return policy(obs); }, seed);
  return trained;
}

bool WalkForward::run(std::int64_t stop_after) {
  results_.clear();
  for (const Fold& fold : make_folds(config_, series_)) {
    FoldResult result;
    result.fold = fold;
    for (const auto& algo : config_.algo_list()) {
      for (int k = 0; k < config_.seeds; ++k) {
        auto trained = train(fold, algo, seed_ + static_cast<std::uint64_t>(k), stop_after);
        if (!trained) return false;
        result.runs[algo].push_back(std::move(*trained));
      }
    }
    for (const auto& baseline : trading_baselines()) {
      const auto env = make_backtest_env(fold_kwargs(fold.test_start, fold.test_end, 0, "box"));
      result.baselines[baseline.name] = run_backtest(*env, baseline.rule, seed_);
    }
    results_.push_back(std::move(result));
  }
  return true;
}

}  // namespace rl::app::stock_trading
