// Study files: a whole one parsed, and every refusal naming the line and the
// reason, before any trial could run.
#include "rl/study/study_file.hpp"

#include <gtest/gtest.h>

#include "rl/config.hpp"

namespace rl::study {
namespace {

const std::string kFrozenLake = R"(name: frozen-lake-alpha
app: frozen_lake
config: slippery_4x4
env_kwargs: {map_name: 4x4}
sets: [episodes=20000]
objective: success_rate
direction: maximize
seeds_per_trial: 2
trials: 40
sampler: tpe
pruner: median
params:
  alpha.start: {type: float, low: 0.01, high: 0.5, log: true}
  gamma: {type: float, low: 0.9, high: 0.9999}
  episodes: {type: int, low: 2000, high: 20000, step: 1000}
  tie_break: {type: categorical, choices: [first, random]}
)";

TEST(StudyFile_Unit, ParsesEveryField) {
  const StudyFile file = parse_study_file(kFrozenLake, "frozen.yaml");
  EXPECT_EQ(file.name, "frozen-lake-alpha");
  EXPECT_EQ(file.app, "frozen_lake");
  EXPECT_EQ(file.config, "slippery_4x4");
  EXPECT_EQ(file.env_kwargs.at("map_name"), "4x4");
  EXPECT_EQ(file.sets, std::vector<std::string>{"episodes=20000"});
  EXPECT_EQ(file.objective, "success_rate");
  EXPECT_EQ(file.direction, Direction::kMaximize);
  EXPECT_EQ(file.seeds_per_trial, 2);
  EXPECT_EQ(file.trials, 40);
  EXPECT_EQ(file.sampler, "tpe");
  EXPECT_EQ(file.pruner, "median");
  EXPECT_EQ(file.fresh_seeds, 10);
  ASSERT_NE(file.params.find("alpha.start"), nullptr);
  EXPECT_TRUE(file.params.find("alpha.start")->log);
  EXPECT_EQ(file.params.find("episodes")->step, 1000);
  EXPECT_EQ(file.spec()["params"].size(), 4u);
  EXPECT_EQ(file.spec(), parse_study_file(kFrozenLake, "elsewhere.yaml").spec())
      << "the spec does not depend on where the file is";
  EXPECT_TRUE(file.report.empty());
  const auto reporting = kFrozenLake + "report: [train_seconds, checks.steps_to_solve]\n";
  EXPECT_EQ(parse_study_file(reporting, "frozen.yaml").report,
            (std::vector<std::string>{"train_seconds", "checks.steps_to_solve"}));
  EXPECT_EQ(parse_study_file(reporting, "frozen.yaml").spec(), file.spec())
      << "what the final word reports does not change the study";
}

/// The message parsing `text` throws, or "" if it parses.
std::string refusal(const std::string& text) {
  try {
    parse_study_file(text, "study.yaml");
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

std::string with(const std::string& from, const std::string& to) {
  std::string text = kFrozenLake;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(StudyFile_Unit, RefusesBadFilesNamingTheLineAndTheReason) {
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases{
      {with("sampler: tpe", "sampler: annealing"), "study.yaml:10: sampler: 'annealing' is not"},
      // Latin-1 text: refused by its line before its name reaches the storage as JSON.
      {with("name: frozen-lake-alpha", "name: \xE9tude"),
       "study.yaml:1: not UTF-8 text (byte 0xE9)"},
      {with("pruner: median", "pruner: hyperband"), "study.yaml:11: pruner: 'hyperband'"},
      {with("direction: maximize", "direction: up"), "study.yaml:7: direction: 'up'"},
      {with("trials: 40", "trials: 0"), "study.yaml:9: trials: must be at least 1"},
      {with("trials: 40", "trials: many"), "trials: 'many' is not a whole number"},
      {with("seeds_per_trial: 2", "seeds: 2"), "study.yaml:8: seeds: unknown field"},
      {with("objective: success_rate\n", ""), "objective: missing"},
      {with("sets: [episodes=20000]", "sets: [episodes]"), "sets: 'episodes' is not key=value"},
      {with("low: 0.01, high: 0.5", "low: 0.6, high: 0.5"), "study.yaml:13"},
      {with("low: 0.01, high: 0.5, log: true", "low: 0, high: 0.5, log: true"), "log"},
      {with("choices: [first, random]", "choices: []"), "choices"},
      {with("type: int", "type: integer"), "study.yaml:15"},
      {with("sampler: tpe", "sampler: grid"), "alpha.start: the grid sampler needs"},
      {"name: [unclosed", "study.yaml:1: malformed YAML"},
      {with("pruner: median\n", "pruner: median\nreport: train_seconds\n"),
       "study.yaml:12: report: must be a list"},
  };
  for (const auto& c : cases) {
    const std::string message = refusal(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "', got '" << message << "'";
  }
  EXPECT_EQ(refusal(kFrozenLake), "");
}

}  // namespace
}  // namespace rl::study
