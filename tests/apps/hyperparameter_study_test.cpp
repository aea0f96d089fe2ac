// The hyperparameter study: jobs shared among worker processes, and the
// workshop mode end to end on a short budget (its trials, statistics, files,
// and a second invocation that reads the trials back instead of training).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "apps/hyperparameter_study/workers.hpp"
#include "apps/hyperparameter_study/workshop_mode.hpp"
#include "rl/files.hpp"
#include "rl/run_lock.hpp"
#include "tests/support/scratch.hpp"

namespace rl::app::study {
namespace {
namespace fs = std::filesystem;

TEST(Workers_Unit, EveryJobRunsOnceAcrossTheWorkers) {
  const auto dir = testing::scratch_path("hyperparameter_study_test", "workers");
  fs::remove_all(dir);
  fs::create_directories(dir);
  run_in_workers(3, 10, [&](int job) {
    std::ofstream(dir / std::to_string(job), std::ios::app) << getpid() << "\n";
  });
  std::set<std::string> writers;
  for (int job = 0; job < 10; ++job) {
    const auto text = read_text_file(dir / std::to_string(job));
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << "job " << job << " ran twice";
    writers.insert(text);
  }
  EXPECT_EQ(writers.size(), 3u) << "three processes shared the jobs";
}

TEST(Workers_Unit, AFailedJobFailsTheRunNamingItsWorker) {
  try {
    run_in_workers(2, 4, [](int job) {
      if (job == 3) throw std::runtime_error("job 3 broke");
    });
    FAIL() << "the failure was lost";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("workers 1"), std::string::npos) << error.what();
  }
  EXPECT_THROW(run_in_workers(0, 1, [](int) {}), std::invalid_argument);
}

TEST(WorkshopMode_App, ComparesTheFourConfigurationsOverSeeds) {
  WorkshopOptions options;
  options.seeds = 4;
  options.episodes = 20;
  options.eval_episodes = 2;
  options.workers = 2;
  options.resamples = 200;
  options.quiet = true;
  options.out = testing::scratch_path("hyperparameter_study_test", "workshop");
  fs::remove_all(options.out);
  const auto summary = run_workshop_mode(options);

  ASSERT_EQ(summary["configs"].size(), 4u);
  const std::vector<std::string> names{"Conservative", "Aggressive", "Balanced", "Slow Decay"};
  const std::vector<std::string> folders{"conservative", "aggressive", "balanced", "slow_decay"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& row = summary["configs"][i];
    EXPECT_EQ(row["name"], names[i]);
    EXPECT_EQ(row["seeds"], 4);
    ASSERT_EQ(row["evals"].size(), 4u);
    const double iqm = row["iqm_eval"].get<double>();
    const double low = row["iqm_eval_ci"][0].get<double>();
    const double high = row["iqm_eval_ci"][1].get<double>();
    EXPECT_LE(low, iqm);
    EXPECT_LE(iqm, high);
    EXPECT_EQ(row["single_seed_eval"], row["evals"][0]) << "seed 0 is the single-seed run";
    // The trial really ran the row's settings.
    const auto config =
        read_text_file(options.out / "trials" / folders[i] / "seed_1" / "config.yaml");
    EXPECT_NE(config.find("episode_limit: 20"), std::string::npos) << config;
  }
  EXPECT_EQ(summary["configs"][1]["learning_rate"], 1e-2);
  for (const char* file : {"summary.json", "REPORT.md", "single_seed.png", "seeds.png"}) {
    EXPECT_TRUE(fs::exists(options.out / file)) << file;
  }
  EXPECT_FALSE(summary["finding"].get<std::string>().empty());
  // The single-seed ranking names ties as ties: "A > B = C > D", each ">"
  // a strictly higher evaluation, each "=" an equal one.
  std::map<std::string, double> single_eval;
  for (const auto& row : summary["configs"]) single_eval[row["name"]] = row["single_seed_eval"];
  const std::string ranking = summary["single_seed_ranking"];
  std::vector<std::string> order;
  std::vector<char> relations;
  std::size_t start = 0;
  for (std::size_t at; (at = ranking.find_first_of(">=", start)) != std::string::npos;
       start = at + 2) {
    order.push_back(ranking.substr(start, at - 1 - start));
    relations.push_back(ranking[at]);
  }
  order.push_back(ranking.substr(start));
  ASSERT_EQ(order.size(), 4u) << ranking;
  for (std::size_t k = 0; k < relations.size(); ++k) {
    const double a = single_eval.at(order[k]), b = single_eval.at(order[k + 1]);
    if (relations[k] == '=') {
      EXPECT_EQ(a, b) << ranking;
    } else {
      EXPECT_GT(a, b) << ranking;
    }
  }
  // The ranking survives when the IQM orders every pair the single seed
  // orders strictly the same way; a tie claims nothing.
  bool survives = true;
  for (const auto& x : summary["configs"]) {
    for (const auto& y : summary["configs"]) {
      if (x["single_seed_eval"].get<double>() > y["single_seed_eval"].get<double>() &&
          !(x["iqm_eval"].get<double>() > y["iqm_eval"].get<double>())) {
        survives = false;
      }
    }
  }
  EXPECT_EQ(summary["ranking_survives"].get<bool>(), survives);

  // Again in the same folder: every trial is read back, none trained again.
  const auto trial = options.out / "trials" / "balanced" / "seed_2" / "summary.json";
  const auto written = fs::last_write_time(trial);
  const auto again = run_workshop_mode(options);
  EXPECT_EQ(fs::last_write_time(trial), written);
  EXPECT_EQ(again["configs"], summary["configs"]);
}

TEST(WorkshopMode_App, ASecondComparisonInTheSameFolderIsRefusedNamingTheFirst) {
  WorkshopOptions options;
  options.seeds = 1;
  options.episodes = 5;
  options.quiet = true;
  options.out = testing::scratch_path("hyperparameter_study_test", "locked");
  fs::remove_all(options.out);
  fs::create_directories(options.out);
  const RunLock first(options.out);  // as a comparison already running there would
  try {
    run_workshop_mode(options);
    ADD_FAILURE() << "a second comparison ran in a locked folder";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("process " + std::to_string(getpid())),
              std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(fs::exists(options.out / "trials")) << "the refused comparison wrote";
}

TEST(WorkshopMode_App, TheFirstSeedIsTheSingleSeedRunAndKeepsItsPlots) {
  WorkshopOptions options;
  options.seeds = 2;
  options.first_seed = 7;
  options.episodes = 10;
  options.eval_episodes = 2;
  options.resamples = 100;
  options.quiet = true;
  options.out = testing::scratch_path("hyperparameter_study_test", "first_seed");
  fs::remove_all(options.out);
  const auto summary = run_workshop_mode(options);
  const auto trials = options.out / "trials" / "balanced";
  EXPECT_FALSE(fs::exists(trials / "seed_0")) << "seeds start at --seed";
  ASSERT_TRUE(fs::exists(trials / "seed_8" / "summary.json"));
  const auto single = nlohmann::json::parse(read_text_file(trials / "seed_7" / "summary.json"));
  EXPECT_EQ(summary["configs"][2]["single_seed_eval"], single["eval_mean_return"]);
  EXPECT_EQ(single["seed"], 7);
  EXPECT_TRUE(fs::exists(trials / "seed_7" / "returns.png")) << "the single-seed run's plots";
  EXPECT_FALSE(fs::exists(trials / "seed_8" / "returns.png")) << "other seeds go without";
}

}  // namespace
}  // namespace rl::app::study
