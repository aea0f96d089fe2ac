#include "rl/study/sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>

namespace rl::study {
namespace {

using nlohmann::json;

SearchSpace four_dimensions() {
  return parse_search_space(R"(
lr: {type: float, low: 1.0e-5, high: 0.1, log: true}
x: {type: float, low: -2, high: 2}
n: {type: int, low: 2000, high: 20000, step: 1000}
optimizer: {type: categorical, choices: [sgd, adam, rmsprop, adagrad]}
)",
                            "four_dimensions");
}

// A bowl with its minimum 0 at lr = 10^-2.5, x = 0.7, n = 14000, adam; each
// term is at most about 1 over its range.
double bowl(const Params& params) {
  const double lr = (std::log10(params.at("lr").get<double>()) + 2.5) / 2.5;
  const double x = (params.at("x").get<double>() - 0.7) / 2.0;
  const double n = (params.at("n").get<double>() - 14000.0) / 12000.0;
  const double optimizer = params.at("optimizer") == "adam" ? 0.0 : 0.5;
  return lr * lr + x * x + n * n + optimizer;
}

// Runs `trials` trials of `sampler` on the noisy bowl (noise sd 0.05) and
// returns the noiseless bowl at the trial with the best noisy value.
double study_best(const Sampler& sampler, std::uint64_t seed, int trials,
                  Direction direction = Direction::kMinimize) {
  const SearchSpace space = four_dimensions();
  Rng rng(derive_seed(seed, "sampler"));
  Rng noise(derive_seed(seed, "noise"));
  std::vector<Trial> history;
  for (int i = 0; i < trials; ++i) {
    Trial trial;
    trial.number = i;
    trial.params = sampler.sample(space, history, direction, rng);
    EXPECT_TRUE(space.contains(trial.params)) << json(trial.params).dump();
    const double value = bowl(trial.params) + 0.05 * standard_normal(noise);
    trial.value = direction == Direction::kMinimize ? value : -value;
    trial.state = TrialState::kComplete;
    history.push_back(trial);
  }
  const auto best = std::min_element(history.begin(), history.end(), [&](auto& a, auto& b) {
    return is_better(*a.value, *b.value, direction);
  });
  return bowl(best->params);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

TEST(TpeSampler_Unit, BeatsRandomSearchOnANoisyBowlInFourDimensions) {
  std::vector<double> tpe;
  std::vector<double> random;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    tpe.push_back(study_best(TpeSampler(), seed, 50));
    random.push_back(study_best(RandomSampler(), seed, 50));
  }
  const double tpe_median = median(tpe);
  const double random_median = median(random);
  std::cout << "best of 50 trials, median over 20 seeds: TPE " << tpe_median << ", random "
            << random_median << "\n";
  // Measured: TPE 0.036, random 0.148; TPE better on 18 of the 20 seeds.
  EXPECT_LT(tpe_median, 0.5 * random_median);
  int tpe_wins = 0;
  for (std::size_t i = 0; i < tpe.size(); ++i) tpe_wins += tpe[i] < random[i];
  std::cout << "TPE better on " << tpe_wins << " of 20 seeds\n";
  EXPECT_GE(tpe_wins, 14);
}

// Maximising -f must propose exactly what minimising f does.
TEST(TpeSampler_Unit, DirectionOnlyFlipsTheRanking) {
  const TpeSampler sampler;
  const SearchSpace space = four_dimensions();
  Rng rng_min(7);
  Rng rng_max(7);
  std::vector<Trial> minimize;
  std::vector<Trial> maximize;
  for (int i = 0; i < 30; ++i) {
    Trial a;
    a.number = i;
    a.params = sampler.sample(space, minimize, Direction::kMinimize, rng_min);
    Trial b;
    b.number = i;
    b.params = sampler.sample(space, maximize, Direction::kMaximize, rng_max);
    ASSERT_EQ(a.params, b.params) << "trial " << i;
    a.state = b.state = TrialState::kComplete;
    a.value = bowl(a.params);
    b.value = -bowl(b.params);
    minimize.push_back(a);
    maximize.push_back(b);
  }
}

TEST(TpeSampler_Unit, StartsWithRandomSearch) {
  const SearchSpace space = four_dimensions();
  Rng tpe_rng(3);
  Rng random_rng(3);
  std::vector<Trial> history;
  for (int i = 0; i < 10; ++i) {
    const auto params = TpeSampler().sample(space, history, Direction::kMinimize, tpe_rng);
    EXPECT_EQ(params, RandomSampler().sample(space, history, Direction::kMinimize, random_rng));
    Trial trial;
    trial.number = i;
    trial.params = params;
    // RUNNING and FAIL trials do not count towards the startup trials.
    trial.state = i % 2 ? TrialState::kRunning : TrialState::kFail;
    history.push_back(trial);
  }
  // Ten finished trials later the model takes over and the draws part.
  for (int i = 0; i < 10; ++i) {
    history[i].state = i % 2 ? TrialState::kComplete : TrialState::kPruned;
    history[i].value = i;
  }
  EXPECT_NE(TpeSampler().sample(space, history, Direction::kMinimize, tpe_rng),
            RandomSampler().sample(space, history, Direction::kMinimize, random_rng));
}

Trial finished(int number, TrialState state, std::optional<double> value,
               std::map<std::int64_t, double> intermediate = {}) {
  Trial trial;
  trial.number = number;
  trial.state = state;
  trial.value = value;
  trial.intermediate_values = std::move(intermediate);
  return trial;
}

std::vector<int> numbers(const std::vector<const Trial*>& trials) {
  std::vector<int> result;
  for (const Trial* trial : trials) result.push_back(trial->number);
  return result;
}

TEST(TpeSampler_Unit, SplitRanksCompleteThenPrunedTrials) {
  // 11 usable trials: the good group holds ceil(1.1) = 2.
  std::vector<Trial> history;
  for (int i = 0; i < 8; ++i) history.push_back(finished(i, TrialState::kComplete, 10.0 - i));
  history.push_back(finished(8, TrialState::kPruned, std::nullopt, {{5, -100.0}}));
  history.push_back(finished(9, TrialState::kPruned, std::nullopt, {{1, -200.0}}));
  history.push_back(finished(10, TrialState::kPruned, std::nullopt));
  history.push_back(finished(11, TrialState::kRunning, std::nullopt));
  history.push_back(finished(12, TrialState::kFail, std::nullopt));
  history.push_back(finished(13, TrialState::kComplete, std::nullopt));  // no value
  history.push_back(finished(14, TrialState::kComplete, std::nan("")));  // not finite

  auto [below, above] = TpeSampler::split(history, Direction::kMinimize);
  EXPECT_EQ(numbers(below), (std::vector<int>{6, 7}));  // values 4 and 3
  EXPECT_EQ(numbers(above), (std::vector<int>{0, 1, 2, 3, 4, 5, 8, 9, 10}));
  std::tie(below, above) = TpeSampler::split(history, Direction::kMaximize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 1}));

  // With one complete trial, the pruned ones fill the good group: the one that
  // got furthest first, whatever its value.
  std::vector<Trial> mostly_pruned;
  mostly_pruned.push_back(finished(0, TrialState::kComplete, 1.0));
  mostly_pruned.push_back(finished(1, TrialState::kPruned, std::nullopt, {{1, -5.0}}));
  mostly_pruned.push_back(finished(2, TrialState::kPruned, std::nullopt, {{3, 50.0}}));
  mostly_pruned.push_back(finished(3, TrialState::kPruned, std::nullopt, {{3, 40.0}}));
  mostly_pruned.push_back(finished(4, TrialState::kPruned, std::nullopt, {{3, std::nan("")}}));
  for (int i = 5; i < 25; ++i) {
    mostly_pruned.push_back(finished(i, TrialState::kPruned, std::nullopt, {{0, 0.0}}));
  }
  // 25 trials: ceil(2.5) = 3 good ones.
  std::tie(below, above) = TpeSampler::split(mostly_pruned, Direction::kMinimize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 2, 3}));
  std::tie(below, above) = TpeSampler::split(mostly_pruned, Direction::kMaximize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 2, 3}));  // 50 then 40, NaN after
  mostly_pruned[2].intermediate_values = {{3, 30.0}};
  mostly_pruned[4].intermediate_values = {{3, 35.0}};
  std::tie(below, above) = TpeSampler::split(mostly_pruned, Direction::kMaximize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 3, 4}));  // 40 and 35
  std::tie(below, above) = TpeSampler::split(mostly_pruned, Direction::kMinimize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 2, 4}));  // 30 and 35
  // A minimised objective whose pruned trials rank by returns, better higher.
  std::tie(below, above) =
      TpeSampler::split(mostly_pruned, Direction::kMinimize, Direction::kMaximize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 3, 4}));
  mostly_pruned[3].intermediate_values = {{3, std::nan("")}};
  mostly_pruned[4].intermediate_values = {{3, 20.0}};
  std::tie(below, above) = TpeSampler::split(mostly_pruned, Direction::kMinimize);
  EXPECT_EQ(numbers(below), (std::vector<int>{0, 2, 4}));
}

// With a good group of one choice only, TPE keeps proposing it.
TEST(TpeSampler_Unit, FollowsTheGoodCategory) {
  SearchSpace space;
  space.add("c", Param::categorical({"a", "b", "c", "d"}));
  space.add("n", Param::integer(0, 0));  // a single value: returned as is
  std::vector<Trial> history;
  for (int i = 0; i < 40; ++i) {
    Trial trial = finished(i, TrialState::kComplete, 1.0);
    trial.params = {{"c", json(std::string(1, char('a' + i % 4)))}, {"n", 0}};
    if (trial.params["c"] == "c") trial.value = 0.0;
    history.push_back(trial);
  }
  Rng rng(1);
  int c = 0;
  for (int i = 0; i < 100; ++i) {
    const auto params = TpeSampler().sample(space, history, Direction::kMinimize, rng);
    c += params.at("c") == "c";
    EXPECT_EQ(params.at("n"), 0);
  }
  EXPECT_GT(c, 90);
}

TEST(TpeSampler_Unit, RefusesBadOptions) {
  TpeOptions options;
  options.n_ei_candidates = 0;
  EXPECT_THROW(TpeSampler{options}, std::invalid_argument);
  options = {};
  options.parzen.prior_weight = -1;
  EXPECT_THROW(TpeSampler{options}, std::invalid_argument);
  Rng rng(0);
  EXPECT_THROW(TpeSampler().sample(SearchSpace{}, {}, Direction::kMinimize, rng),
               std::invalid_argument);
}

TEST(RandomSampler_Unit, DrawsCoverTheSpaceUniformly) {
  const SearchSpace space = four_dimensions();
  Rng rng(2);
  const int n = 20000;
  int low_lr = 0;
  int negative_x = 0;
  std::map<std::int64_t, int> ns;
  std::map<std::string, int> optimizers;
  for (int i = 0; i < n; ++i) {
    const auto params = RandomSampler().sample(space, {}, Direction::kMinimize, rng);
    ASSERT_TRUE(space.contains(params)) << json(params).dump();
    ASSERT_TRUE(params.at("n").is_number_integer());
    low_lr += params.at("lr").get<double>() < std::sqrt(1e-5 * 0.1);  // below the geometric mean
    negative_x += params.at("x").get<double>() < 0.0;
    ++ns[params.at("n").get<std::int64_t>()];
    ++optimizers[params.at("optimizer").get<std::string>()];
  }
  EXPECT_NEAR(low_lr / double(n), 0.5, 0.02);
  EXPECT_NEAR(negative_x / double(n), 0.5, 0.02);
  ASSERT_EQ(ns.size(), 19u);  // 2000, 3000, ..., 20000, the ends as often as the rest
  for (const auto& [value, count] : ns) EXPECT_NEAR(count / double(n), 1.0 / 19, 0.01) << value;
  ASSERT_EQ(optimizers.size(), 4u);
  for (const auto& [name, count] : optimizers) EXPECT_NEAR(count / double(n), 0.25, 0.02) << name;
}

TEST(GridSampler_Unit, CoversItsGridExactlyOnce) {
  const SearchSpace space = parse_search_space(R"(
x: {type: float, low: 0, high: 1, grid: [0.1, 0.2, 0.3]}
n: {type: int, low: 2, high: 7, step: 2}
c: {type: categorical, choices: [a, b]}
)",
                                               "grid");
  const auto grid = GridSampler::grid(space);
  ASSERT_EQ(grid.size(), 18u);
  EXPECT_EQ(grid.front(), (Params{{"x", 0.1}, {"n", 2}, {"c", "a"}}));
  EXPECT_EQ(grid[1], (Params{{"x", 0.1}, {"n", 2}, {"c", "b"}}));  // the last varies fastest
  EXPECT_EQ(grid.back(), (Params{{"x", 0.3}, {"n", 6}, {"c", "b"}}));

  const GridSampler sampler;
  Rng rng(4);
  std::vector<Trial> history;
  std::set<Params> seen;
  for (int i = 0; i < 18; ++i) {
    ASSERT_FALSE(sampler.exhausted(space, history));
    Trial trial;
    trial.number = i;
    trial.params = sampler.sample(space, history, Direction::kMinimize, rng);
    // Whatever became of a point's trial, the point is taken.
    trial.state = std::vector<TrialState>{TrialState::kComplete, TrialState::kFail,
                                          TrialState::kPruned, TrialState::kRunning}[i % 4];
    EXPECT_TRUE(seen.insert(trial.params).second) << "point proposed twice";
    EXPECT_EQ(GridSampler::untaken(space, history).size(), 18u - i);
    history.push_back(trial);
  }
  EXPECT_EQ(seen, std::set<Params>(grid.begin(), grid.end()));
  EXPECT_TRUE(sampler.exhausted(space, history));
  EXPECT_THROW(sampler.sample(space, history, Direction::kMinimize, rng), GridExhausted);
}

TEST(GridSampler_Unit, ShufflesAndMatchesPointsByValue) {
  SearchSpace space;
  space.add("n", Param::integer(0, 99));
  Rng rng(0);
  // A random pick among the untaken points, not a sweep from the first.
  std::vector<Trial> history;
  for (int i = 0; i < 5; ++i) {
    Trial trial;
    trial.number = i;
    trial.params = GridSampler().sample(space, history, Direction::kMinimize, rng);
    history.push_back(trial);
  }
  int in_order = 0;
  for (int i = 0; i < 5; ++i) in_order += history[i].params.at("n") == i;
  EXPECT_LT(in_order, 5);
  // A trial's 3.0 is the point 3, and keys outside the space do not matter.
  Trial enqueued;
  enqueued.params = {{"n", 3.0}, {"other", "x"}};
  const auto untaken = GridSampler::untaken(space, {enqueued});
  EXPECT_EQ(untaken.size(), 99u);
  EXPECT_EQ(std::count(untaken.begin(), untaken.end(), Params{{"n", 3}}), 0);
}

TEST(GridSampler_Unit, RefusesFloatsWithoutAGridAndHugeGrids) {
  SearchSpace space;
  space.add("x", Param::floating(0, 1));
  Rng rng(0);
  try {
    GridSampler().sample(space, {}, Direction::kMinimize, rng);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("x: a float parameter needs a grid"),
              std::string::npos)
        << error.what();
  }
  SearchSpace huge;
  huge.add("a", Param::integer(0, 9999));
  huge.add("b", Param::integer(0, 9999));
  EXPECT_THROW(GridSampler::grid(huge), std::invalid_argument);
}

}  // namespace
}  // namespace rl::study
