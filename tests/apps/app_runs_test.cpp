// The apps' runs as library functions, as the hyperparameter study calls them:
// in-process, by name, quiet, with a pruning callback.
#include "apps/common/app_runs.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/support/scratch.hpp"

namespace rl::app {
namespace {

RunRequest short_cartpole_dqn(const std::string& name) {
  RunRequest request;
  request.options.sets = {"total_steps=3000", "learning_starts=500", "eval_episodes=2",
                          "check.episodes=0"};
  request.options.out = testing::scratch_path("app_runs_test", name).string();
  std::filesystem::remove_all(request.options.out);
  request.quiet = true;
  return request;
}

TEST(AppRuns_App, CartPoleDqnRunsInProcessAndReturnsItsSummary) {
  const auto request = short_cartpole_dqn("dqn");
  const auto summary = find_app_run("cartpole_dqn")(request);
  EXPECT_EQ(summary["app"], "cartpole_dqn");
  EXPECT_EQ(summary["env_steps"], 3000);
  EXPECT_TRUE(summary["eval_mean_return"].is_number());
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(request.options.out) / "policy.pt"));
  // The same request again: the same numbers (nothing global carried over).
  auto again = short_cartpole_dqn("dqn_again");
  EXPECT_EQ(find_app_run("cartpole_dqn")(again)["eval_mean_return"], summary["eval_mean_return"]);
}

TEST(AppRuns_App, ACheckCallbackPrunesATrial) {
  auto request = short_cartpole_dqn("pruned");
  // A check after every episode of 10 or more, each reported; stop at the second.
  request.options.sets.insert(request.options.sets.end(),
                              {"total_steps=20000", "check.episodes=2", "check.solved_return=500",
                               "check.trigger_margin=490", "check.min_gap=0"});
  int reports = 0;
  request.callbacks.on_check = [&](double, std::int64_t) { return ++reports < 2; };
  const auto summary = find_app_run("cartpole_dqn")(request);
  EXPECT_TRUE(summary["pruned"].get<bool>());
  EXPECT_EQ(reports, 2);
  EXPECT_LT(summary["env_steps"].get<int>(), 20000);
}

/// The PNG files in a run folder.
std::vector<std::string> plots_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".png") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AppRuns_App, ARunWithoutPlotsWritesNoneAndTheSameNumbers) {
  for (const std::string app : {"cartpole_dqn", "frozen_lake"}) {
    RunRequest with = short_cartpole_dqn(app + "_plots");
    RunRequest without = short_cartpole_dqn(app + "_no_plots");
    if (app == "frozen_lake") with.options.sets = without.options.sets = {"episodes=300"};
    without.plots = false;
    const auto a = find_app_run(app)(with);
    const auto b = find_app_run(app)(without);
    EXPECT_FALSE(plots_in(with.options.out).empty()) << app;
    EXPECT_EQ(plots_in(without.options.out), std::vector<std::string>{}) << app;
    EXPECT_EQ(a["eval_mean_return"], b["eval_mean_return"]) << app;
    EXPECT_EQ(a["env_steps"], b["env_steps"]) << app;
  }
}

TEST(AppRuns_App, UnknownNamesListTheKnownOnes) {
  try {
    find_app_run("no_such_app");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("cartpole_dqn"), std::string::npos) << error.what();
  }
  EXPECT_EQ(app_run_names(), (std::vector<std::string>{"cartpole_dqn", "continuous_control",
                                                       "frozen_lake", "lunar_lander", "multi_agent",
                                                       "stock_trading", "windy_mountain_car"}));
}

TEST(AppRuns_App, ADryRunChecksTheConfigAndRunsNothing) {
  // A key each app has, set to a value it accepts, then to one it refuses.
  const std::vector<std::pair<std::string, std::string>> keys{
      {"cartpole_dqn", "gamma"}, {"continuous_control", "gamma"},    {"frozen_lake", "gamma"},
      {"lunar_lander", "gamma"}, {"windy_mountain_car", "episodes"}, {"stock_trading", "dqn.gamma"},
      {"multi_agent", "gamma"}};
  for (const auto& [app, key] : keys) {
    RunRequest request;
    request.dry_run = true;
    request.options.out = testing::scratch_path("app_runs_test", "dry_" + app).string();
    std::filesystem::remove_all(request.options.out);
    request.options.sets = {key + "=0.875"};
    if (key == "episodes") request.options.sets = {key + "=321"};
    const auto summary = find_app_run(app)(request);
    EXPECT_TRUE(summary["dry_run"].get<bool>()) << app;
    const auto config = summary["config"].get<std::string>();
    EXPECT_NE(config.find(key == "episodes" ? "episodes: 321" : "gamma: 0.875"), std::string::npos)
        << app << ":\n"
        << config;
    EXPECT_FALSE(std::filesystem::exists(request.options.out)) << app << " made a run folder";
    const auto objectives = summary["objectives"].get<std::vector<std::string>>();
    EXPECT_NE(std::find(objectives.begin(), objectives.end(), "eval_mean_return"), objectives.end())
        << app;

    request.options.sets = {"no_such_key=1"};
    try {
      find_app_run(app)(request);
      ADD_FAILURE() << app << " accepted an unknown key";
    } catch (const std::exception& error) {
      EXPECT_NE(std::string(error.what()).find("no_such_key"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace rl::app
