// WorkshopStockTrading-v0 against the workshop's StockTradingEnv (exercise 6):
// its price path as numpy draws it, and steps computed by hand from its rules.
#include "envs/finance/workshop_stock_trading.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "envs/registry.hpp"
#include "rl/env_checker.hpp"

namespace rl {
namespace {

TEST(WorkshopStockTrading_Reference, ThePathIsTheWorkshopsNumpyPath) {
  // The workshop's generate_stock_data() under numpy 1.24 (Debian 12): prices[:6],
  // prices[-1], min and max.
  const WorkshopStockTrading env;
  const auto& p = env.prices();
  ASSERT_EQ(p.size(), 1000u);
  const std::vector<double> first{100.0,
                                  101.09342830602246,
                                  100.91496948997384,
                                  102.32311384069256,
                                  105.5422601021335,
                                  105.15354083465878};
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(p[i], first[i]) << i;
  EXPECT_EQ(p.back(), 326.2306618816054);
  EXPECT_EQ(*std::min_element(p.begin(), p.end()), 82.17958997086465);
  EXPECT_EQ(*std::max_element(p.begin(), p.end()), 379.8497588860022);
}

TEST(WorkshopStockTrading_Reference, BuyingPaysTheCostAndSellingReceivesLess) {
  WorkshopStockTrading env;
  const auto& p = env.prices();
  env.reset(0);
  // Buy at 100: int(10000 / 100.1) = 99 shares for 99 * 100 * 1.001 = 9909.9.
  auto step = env.step(WorkshopStockTrading::kBuy);
  EXPECT_EQ(env.shares(), 99);
  EXPECT_DOUBLE_EQ(env.balance(), 10000 - 99 * 100 * 1.001);
  EXPECT_DOUBLE_EQ(step.reward, (10000 - 99 * 100 * 1.001 + 99 * p[1]) - 10000);
  EXPECT_FLOAT_EQ(step.observation[0], static_cast<float>(p[1]));
  EXPECT_FLOAT_EQ(step.observation[2], 99.0f);
  EXPECT_EQ(step.observation[3], 0.0f) << "no trend before step 5";
  // Buying again with 90.10 left buys nothing.
  step = env.step(WorkshopStockTrading::kBuy);
  EXPECT_EQ(env.shares(), 99);
  // Sell all at p[2], for 99 * p[2] * 0.999.
  const double cash = env.balance();
  step = env.step(WorkshopStockTrading::kSell);
  EXPECT_EQ(env.shares(), 0);
  EXPECT_DOUBLE_EQ(env.balance(), cash + 99 * p[2] * 0.999);
  EXPECT_DOUBLE_EQ(step.reward, env.balance() - (cash + 99 * p[2]));
  EXPECT_LT(step.reward, 0) << "selling costs 0.1 %";
}

TEST(WorkshopStockTrading_Reference, HoldEarnsTheBonusInAnUptrendWithoutShares) {
  WorkshopStockTrading env;
  const auto& p = env.prices();
  env.reset(0);
  // The first step whose next trend is above 1 %.
  int t = 5;
  while ((p[t + 1] - p[t + 1 - 5]) / p[t + 1 - 5] <= 0.01) ++t;
  env.set_state({static_cast<double>(t), 10000, 0});
  EXPECT_EQ(env.step(WorkshopStockTrading::kHold).reward, 1.0)
      << "the bonus pays whether or not shares are held";
  env.set_state({static_cast<double>(t), 10000, 0});
  EXPECT_EQ(env.step(WorkshopStockTrading::kSell).reward, 0.0) << "only Hold earns it";
}

TEST(WorkshopStockTrading_Reference, AnEpisodeIs999StepsAndReplaysThePath) {
  auto env = make_env<Eigen::VectorXf, int>("WorkshopStockTrading-v0");
  for (int episode = 0; episode < 2; ++episode) {
    env->reset(episode);
    int steps = 0;
    StepResult<Eigen::VectorXf> step{Eigen::VectorXf()};
    do {
      step = env->step(WorkshopStockTrading::kHold);
      ++steps;
    } while (!step.done());
    EXPECT_EQ(steps, 999);
    EXPECT_TRUE(step.terminated);
    EXPECT_FALSE(step.truncated);
    EXPECT_FLOAT_EQ(step.observation[0], 326.2306618816054f) << "the same path each episode";
  }
}

TEST(WorkshopStockTrading_Unit, FreshPathsComeFromTheResetSeed) {
  WorkshopStockTradingParams params;
  params.fresh_paths = true;
  WorkshopStockTrading env(params);
  env.reset(42);
  EXPECT_EQ(env.prices().back(), 326.2306618816054) << "seed 42 is the workshop's path";
  env.reset(7);
  const auto seven = env.prices();
  EXPECT_NE(seven.back(), 326.2306618816054);
  env.reset();
  EXPECT_NE(env.prices(), seven) << "no seed: the stream's next path";
  env.reset(7);
  EXPECT_EQ(env.prices(), seven);
}

TEST(WorkshopStockTrading_Unit, ASavedEnvContinuesExactly) {
  WorkshopStockTradingParams params;
  params.fresh_paths = true;
  WorkshopStockTrading env(params);
  env.reset(3);
  for (int i = 0; i < 10; ++i) env.step(i % 3);
  std::stringstream saved;
  env.save(saved);
  WorkshopStockTrading copy(params);
  copy.load(saved);
  for (int i = 0; i < 20; ++i) {
    const auto a = env.step(i % 3), b = copy.step(i % 3);
    EXPECT_EQ(a.reward, b.reward) << i;
    EXPECT_EQ(a.observation, b.observation) << i;
  }
  env.reset(), copy.reset();
  EXPECT_EQ(env.prices(), copy.prices()) << "the path stream continues too";
}

TEST(WorkshopStockTrading_Unit, PassesTheEnvCheckerAndRefusesBadKeywords) {
  const auto results = check_env([] {
    return make("WorkshopStockTrading-v0", {{"fresh_paths", "true"}});
  });
  for (const auto& r : results) {
    EXPECT_NE(r.status, CheckResult::Status::kFail) << r.name << ": " << r.detail;
  }
  EXPECT_THROW(make("WorkshopStockTrading-v0", {{"transaction_cost", "1.5"}}),
               std::invalid_argument);
  EXPECT_THROW(make("WorkshopStockTrading-v0", {{"n_steps", "1"}}), std::invalid_argument);
  EXPECT_THROW(make("WorkshopStockTrading-v0", {{"path_seed", "-1"}}), std::invalid_argument);
}

}  // namespace
}  // namespace rl
