// Parameter importances: the parameter the value depends on comes first, a
// categorical one is binned by its choices, and degenerate histories give zeros.
#include "rl/study/importance.hpp"

#include <gtest/gtest.h>

#include "rl/random.hpp"

namespace rl::study {
namespace {

SearchSpace space_of_three() {
  SearchSpace space;
  space.add("lr", Param::floating(1e-4, 1e-1, /*log=*/true));
  space.add("noise", Param::floating(0.0, 1.0));
  space.add("kind", Param::categorical({"a", "b"}));
  return space;
}

Trial complete(int number, Params params, double value) {
  Trial trial;
  trial.number = number;
  trial.state = TrialState::kComplete;
  trial.params = std::move(params);
  trial.value = value;
  return trial;
}

TEST(ParamImportance_Unit, TheParameterTheValueDependsOnComesFirst) {
  Rng rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Trial> history;
  for (int i = 0; i < 200; ++i) {
    const double log_lr = -4 + 3 * unit(rng);
    const double noise = unit(rng);
    const std::string kind = i % 2 ? "a" : "b";
    // The value follows lr closely, the category a little, noise not at all.
    const double value =
        -(log_lr + 2.5) * (log_lr + 2.5) + (kind == "a" ? 1.0 : 0.0) + 0.05 * unit(rng);
    history.push_back(
        complete(i, {{"lr", std::pow(10.0, log_lr)}, {"noise", noise}, {"kind", kind}}, value));
  }
  Trial pruned;
  pruned.number = 200;
  pruned.state = TrialState::kPruned;
  pruned.params = {{"lr", 1e-3}, {"noise", 0.5}, {"kind", "a"}};
  history.push_back(pruned);  // left out: no value

  const auto importances = param_importances(space_of_three(), history);
  ASSERT_EQ(importances.size(), 3u);
  EXPECT_EQ(importances[0].name, "lr");
  EXPECT_EQ(importances[1].name, "kind");
  EXPECT_EQ(importances[2].name, "noise");
  EXPECT_GT(importances[0].omega_squared, 0.4);
  EXPECT_LT(importances[2].omega_squared, 0.05) << "a parameter that did nothing";
  double sum = 0;
  for (const auto& entry : importances) sum += entry.importance;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(ParamImportance_Unit, TooFewOrEqualValuesGiveZeros) {
  const auto space = space_of_three();
  const Params params{{"lr", 1e-3}, {"noise", 0.5}, {"kind", "a"}};
  for (const auto& history :
       {std::vector<Trial>{}, std::vector<Trial>{complete(0, params, 1.0)},
        std::vector<Trial>{complete(0, params, 1.0), complete(1, params, 1.0)}}) {
    for (const auto& entry : param_importances(space, history)) {
      EXPECT_EQ(entry.importance, 0.0) << entry.name;
    }
  }
}

}  // namespace
}  // namespace rl::study
