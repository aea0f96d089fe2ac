// StockTrading-v0: steps computed by hand on a short series, the features'
// scale, no look-ahead (every row after t changed or deleted leaves everything
// up to t bitwise identical), and the registry's keywords.
#include "envs/finance/stock_trading.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "envs/registry.hpp"
#include "rl/env_checker.hpp"

namespace rl {
namespace {

/// A monthly file of `n` rows: the price rises 1 % a month, the dividend is 1.2 a year.
std::string monthly_text(int n) {
  std::string text = "Date,SP500,Dividend,Long Interest Rate\n";
  double price = 100;
  for (int i = 0; i < n; ++i) {
    text += fmt::format("{:04}-{:02}-01,{},1.2,4.0\n", 2000 + i / 12, 1 + i % 12, price);
    price *= 1.01;
  }
  return text;
}

TEST(StockTrading_Unit, AStepPaysTheCostOnTheChangeAndEarnsTheNextReturn) {
  const auto series = parse_market_csv(monthly_text(16), "monthly.csv");
  StockTradingParams params;
  params.cost = 0.001;
  StockTrading<int> env(params, series);
  env.reset(0);
  EXPECT_EQ(env.period(), 12u) << "the first period with 12 of history";
  const double r13 = series.total_return(13);
  EXPECT_DOUBLE_EQ(r13, (series.prices[13] + 1.2 / 12) / series.prices[12] - 1);
  // All in: pay 0.1 % of the equity, then earn r13 on all of it.
  auto step = env.step(2);
  EXPECT_DOUBLE_EQ(env.equity(), (1 - 0.001) * (1 + r13));
  EXPECT_DOUBLE_EQ(step.reward, std::log(env.equity()));
  EXPECT_DOUBLE_EQ(env.position(), 1.0);
  EXPECT_FLOAT_EQ(step.observation[6], 1.0f);
  // Half out: the cost is on the half sold; the cash half earns nothing.
  const double before = env.equity();
  const double r14 = series.total_return(14);
  step = env.step(1);
  const double invested = before * (1 - 0.001 * 0.5);
  EXPECT_DOUBLE_EQ(env.equity(), invested * (1 + 0.5 * r14));
  EXPECT_DOUBLE_EQ(env.position(), 0.5 * (1 + r14) / (1 + 0.5 * r14)) << "drifts with the market";
  EXPECT_FALSE(step.done());
  step = env.step(1);
  EXPECT_TRUE(step.terminated) << "period 15 is the last";
}

TEST(StockTrading_Unit, FeaturesAreScaledToOrderOne) {
  const auto series = load_market_csv(default_market_data());
  const auto features = market_features(series);
  for (int column = 0; column < 6; ++column) {
    const auto values = features.col(column).tail(features.rows() - 12);
    const double mean = values.mean();
    const double spread = std::sqrt((values.array() - mean).square().mean());
    EXPECT_GT(spread, 0.2) << column;
    EXPECT_LT(spread, 3.0) << column;
    EXPECT_LT(std::abs(mean), 3.0) << column;
  }
  EXPECT_TRUE(std::isnan(features(11, 0))) << "no features before 12 periods of history";
}

/// Plays a fixed policy (all in when the 12-period return is positive, else
/// out) over the whole range; the observations and actions up to `period`.
std::pair<std::vector<Eigen::VectorXf>, std::vector<int>> play(const MarketSeries& series,
                                                               std::size_t period) {
  StockTrading<int> env(StockTradingParams{}, series);
  std::vector<Eigen::VectorXf> seen{env.reset(0)};
  std::vector<int> actions;
  while (env.period() < period) {
    const int action = seen.back()[3] > 0 ? 2 : 0;
    actions.push_back(action);
    seen.push_back(env.step(action).observation);
  }
  return {seen, actions};
}

TEST(StockTrading_Reference, NothingAfterPeriodTReachesTheAgentBeforeIt) {
  const auto series = load_market_csv(default_market_data());
  const std::size_t t = 900;  // 1945
  const auto original = play(series, t);
  MarketSeries changed = series;
  for (std::size_t i = t + 1; i < changed.size(); ++i) {
    changed.prices[i] *= i % 2 ? 1.7 : 0.4;
    changed.dividends[i] = i % 3 ? std::optional<double>(50.0) : std::nullopt;
  }
  MarketSeries cut = series.between(std::nullopt, series.dates[t + 1]);  // one row after t
  for (const auto* other : {&changed, &cut}) {
    const auto replayed = play(*other, t);
    ASSERT_EQ(replayed.first.size(), original.first.size());
    for (std::size_t i = 0; i < original.first.size(); ++i) {
      ASSERT_EQ(replayed.first[i], original.first[i]) << "observation " << i;
    }
    EXPECT_EQ(replayed.second, original.second);
  }
}

TEST(StockTrading_Unit, BoxPositionsAreClippedToTheUnitInterval) {
  const auto series = parse_market_csv(monthly_text(16), "monthly.csv");
  StockTrading<Eigen::VectorXf> env(StockTradingParams{}, series);
  env.reset(0);
  env.step(Eigen::VectorXf::Constant(1, 1.7f));
  EXPECT_DOUBLE_EQ(env.position(), 1.0);
  env.step(Eigen::VectorXf::Constant(1, -0.3f));
  EXPECT_DOUBLE_EQ(env.position(), 0.0);
}

TEST(StockTrading_Unit, WindowsStartAtRandomInsideTheRange) {
  auto env = make_env<Eigen::VectorXf, int>(
      "StockTrading-v0", {{"start", "1950-01-01"}, {"end", "1999-12-01"}, {"window", "60"}});
  auto& trading = dynamic_cast<const StockTrading<int>&>(env->unwrapped());
  std::set<std::size_t> starts;
  for (int seed = 0; seed < 20; ++seed) {
    env->reset(seed);
    starts.insert(trading.first_period());
    EXPECT_EQ(trading.last_period() - trading.first_period(), 60u);
    EXPECT_LE(parse_date("1950-01-01"), trading.series().dates[trading.first_period()]);
    EXPECT_LE(trading.series().dates[trading.last_period()], parse_date("1999-12-01"));
  }
  EXPECT_GT(starts.size(), 10u);
  env->reset(3);
  const auto first = trading.first_period();
  env->reset(3);
  EXPECT_EQ(trading.first_period(), first) << "the same seed, the same window";
}

TEST(StockTrading_Unit, PassesTheEnvCheckerAndRefusesBadKeywords) {
  for (const char* positions : {"discrete", "box"}) {
    const auto results = check_env([&] {
      return make("StockTrading-v0", {{"window", "24"}, {"positions", positions}});
    });
    for (const auto& r : results) {
      EXPECT_NE(r.status, CheckResult::Status::kFail)
          << positions << " " << r.name << ": " << r.detail;
    }
  }
  const auto refusal = [](const Kwargs& kwargs) {
    try {
      make("StockTrading-v0", kwargs);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal({{"positions", "long"}}).find("positions"), std::string::npos);
  EXPECT_NE(refusal({{"start", "2000-01-01"}, {"end", "1990-01-01"}}).find("after"),
            std::string::npos);
  EXPECT_NE(refusal({{"start", "1990-13-01"}}).find("start"), std::string::npos);
  EXPECT_NE(refusal({{"start", "2020-01-01"}, {"window", "200"}}).find("window 200"),
            std::string::npos);
  EXPECT_NE(refusal({{"data", "/nonexistent/prices.csv"}}).find("/nonexistent/prices.csv"),
            std::string::npos);
  EXPECT_NE(refusal({{"cost", "-0.1"}}).find("cost"), std::string::npos);
}

}  // namespace
}  // namespace rl
