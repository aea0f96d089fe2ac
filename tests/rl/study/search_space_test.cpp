#include "rl/study/search_space.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rl/config.hpp"

namespace rl::study {
namespace {

using nlohmann::json;

TEST(SearchSpace_Unit, ParsesEachTypeInFileOrder) {
  const auto space = parse_search_space(R"(
alpha.start: {type: float, low: 0.01, high: 0.5, log: true}
episodes: {type: int, low: 2000, high: 20000, step: 1000}
tie_break: {type: categorical, choices: [first, random]}
gamma:
  type: float
  low: 0.9
  high: 0.999
)",
                                        "space.yaml");
  ASSERT_EQ(space.size(), 4u);
  std::vector<std::string> names;
  for (const auto& [name, param] : space) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"alpha.start", "episodes", "tie_break", "gamma"}));

  const Param& alpha = *space.find("alpha.start");
  EXPECT_EQ(alpha.type, ParamType::kFloat);
  EXPECT_DOUBLE_EQ(alpha.low, 0.01);
  EXPECT_DOUBLE_EQ(alpha.high, 0.5);
  EXPECT_TRUE(alpha.log);
  const Param& episodes = *space.find("episodes");
  EXPECT_EQ(episodes.type, ParamType::kInt);
  EXPECT_EQ(episodes.step, 1000);
  EXPECT_FALSE(episodes.log);
  const Param& tie_break = *space.find("tie_break");
  EXPECT_EQ(tie_break.type, ParamType::kCategorical);
  EXPECT_EQ(tie_break.choices, (std::vector<json>{"first", "random"}));
  EXPECT_FALSE(space.find("gamma")->log);
  EXPECT_EQ(space.find("nothing"), nullptr);
}

TEST(SearchSpace_Unit, MapsWithoutTypeGroupDottedKeys) {
  const auto space = parse_search_space(R"(
alpha:
  start: {type: float, low: 0.1, high: 1}
  end: {type: float, low: 0.0, high: 0.1}
)",
                                        "space.yaml");
  ASSERT_NE(space.find("alpha.start"), nullptr);
  ASSERT_NE(space.find("alpha.end"), nullptr);
  EXPECT_EQ(space.size(), 2u);
}

TEST(SearchSpace_Unit, ChoicesKeepTheirYamlTypes) {
  const auto space = parse_search_space(
      R"(c: {type: categorical, choices: [first, 3, 0.5, true, "1", [64, 64], null]})", "s");
  const auto& choices = space.find("c")->choices;
  ASSERT_EQ(choices.size(), 7u);
  EXPECT_TRUE(choices[0].is_string());
  EXPECT_TRUE(choices[1].is_number_integer());
  EXPECT_TRUE(choices[2].is_number_float());
  EXPECT_TRUE(choices[3].is_boolean());
  EXPECT_EQ(choices[4], json("1"));  // quoted: a string
  EXPECT_EQ(choices[5], json::array({64, 64}));
  EXPECT_TRUE(choices[6].is_null());
}

TEST(SearchSpace_Unit, IntRangeOffTheStepLosesItsTopAsInOptuna) {
  const auto space =
      parse_search_space("n: {type: int, low: 2000, high: 20500, step: 1000}", "space.yaml");
  EXPECT_DOUBLE_EQ(space.find("n")->high, 20000.0);
  EXPECT_DOUBLE_EQ(Param::integer(0, 10, 3).high, 9.0);
  EXPECT_DOUBLE_EQ(Param::integer(0, 9, 3).high, 9.0);
}

TEST(SearchSpace_Unit, ContainsChecksBoundsStepAndChoices) {
  const Param n = Param::integer(2, 10, 2);
  EXPECT_TRUE(n.contains(4));
  EXPECT_TRUE(n.contains(4.0));
  EXPECT_FALSE(n.contains(5));
  EXPECT_FALSE(n.contains(12));
  EXPECT_FALSE(n.contains("4"));
  const Param x = Param::floating(0.0, 1.0);
  EXPECT_TRUE(x.contains(1.0));
  EXPECT_FALSE(x.contains(1.5));
  EXPECT_FALSE(x.contains(true));
  const Param c = Param::categorical({"a", 1});
  EXPECT_EQ(c.choice_index("a"), 0);
  EXPECT_EQ(c.choice_index(1.0), 1);
  EXPECT_FALSE(c.contains(true));  // a boolean is not the number 1
  EXPECT_FALSE(c.contains("b"));

  SearchSpace space;
  space.add("n", n);
  space.add("c", c);
  EXPECT_TRUE(space.contains({{"n", 4}, {"c", "a"}}));
  EXPECT_FALSE(space.contains({{"n", 4}}));
  EXPECT_FALSE(space.contains({{"n", 4}, {"c", "a"}, {"extra", 1}}));
  EXPECT_THROW(space.add("n", n), std::invalid_argument);
}

TEST(SearchSpace_Unit, GridPoints) {
  EXPECT_EQ(Param::integer(2, 7, 2).grid_points(), (std::vector<json>{2, 4, 6}));
  EXPECT_EQ(Param::categorical({"a", "b"}).grid_points(), (std::vector<json>{"a", "b"}));
  EXPECT_THROW(Param::floating(0, 1).grid_points(), std::invalid_argument);
  const auto space = parse_search_space(
      "x: {type: float, low: 0, high: 1, grid: [0.25, 0.5]}\n"
      "n: {type: int, low: 1, high: 100, grid: [1, 10, 100]}",
      "s");
  EXPECT_EQ(space.find("x")->grid_points(), (std::vector<json>{0.25, 0.5}));
  EXPECT_EQ(space.find("n")->grid_points(), (std::vector<json>{1, 10, 100}));
}

// The message of the SearchSpaceError that parsing `yaml` throws.
std::string parse_error(const std::string& yaml) {
  try {
    parse_search_space(yaml, "space.yaml");
  } catch (const SearchSpaceError& error) {
    return error.what();
  }
  return "no error";
}

// Each refusal names the file, the line and the parameter, and says why.
TEST(SearchSpace_Unit, RefusalsNameTheFileLineKeyAndReason) {
  struct Case {
    std::string yaml;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"ok: {type: float, low: 0, high: 1}\nlr: {type: float, low: 0.5, high: 0.1}",
       "space.yaml:2: lr: low 0.5 is above high 0.1"},
      {"n: {type: int, low: 10, high: 2}", "space.yaml:1: n: low 10 is above high 2"},
      {"\nlr: {type: float, low: 0, high: 1, log: true}",
       "space.yaml:2: lr: a log scale needs low > 0, got low 0"},
      {"lr: {type: float, low: -1, high: 1, log: true}", "space.yaml:1: lr: a log scale needs low"},
      {"n: {type: int, low: 0, high: 8, log: true}", "space.yaml:1: n: a log scale needs low > 0"},
      {"n: {type: int, low: 1, high: 8, step: 2, log: true}",
       "space.yaml:1: n: a log scale needs step 1, got 2"},
      {"\n\nc: {type: categorical, choices: []}", "space.yaml:3: c: choices must not be empty"},
      {"c: {type: categorical, choices: [a, a]}", "space.yaml:1: c: choice \"a\" appears twice"},
      {"c: {type: categorical, choices: [{a: 1}]}", "c: choices may hold scalars or flat lists"},
      {"c: {type: categorical}", "space.yaml:1: c: a categorical parameter needs choices"},
      {"x: {type: double, low: 0, high: 1}",
       "space.yaml:1: x: unknown type 'double' (float, int or categorical)"},
      {"x:\n  type: float\n  low: 0\n  hihg: 1",
       "space.yaml:4: x: unknown field 'hihg' for a float parameter (fields: type, low, high, "
       "log, grid)"},
      {"x: {type: float, low: 0, high: 1, step: 0.1}", "x: unknown field 'step' for a float"},
      {"c: {type: categorical, choices: [a], low: 0}", "c: unknown field 'low'"},
      {"n: {type: int, low: 0, high: 10, step: 0}",
       "space.yaml:1: n: step must be positive, got 0"},
      {"n: {type: int, low: 0, high: 10, step: -2}", "n: step must be positive, got -2"},
      {"n: {type: int, low: 0.5, high: 10}", "n: low = '0.5' is not an integer"},
      {"x: {type: float, low: zero, high: 1}", "x: low = 'zero' is not a finite number"},
      {"x: {type: float, high: 1}", "x: a float parameter needs low"},
      {"x: {type: float, low: 0, high: 1, log: maybe}", "x: log = 'maybe' is not true or false"},
      {"x: {type: float, low: 0, high: 1, grid: [0.5, 2]}",
       "x: grid point 2 is outside the parameter's range"},
      {"n: {type: int, low: 0, high: 10, step: 5, grid: [0, 3]}", "n: grid point 3 is outside"},
      {"x: {type: float, low: 0, high: 1, grid: []}", "x: grid must not be empty"},
      {"x: 0.5", "space.yaml:1: x: expected a parameter"},
      {"x: {low: 0, high: 1}", "x: a parameter needs a type"},
      {"x: {type: float, low: 0, high: 1}\nx: {type: float, low: 0, high: 2}",
       "space.yaml:2: x: defined twice"},
      {"x: {type: float, low: [0, 1], high: 1}", "x: low must be a single value"},
      {"[1, 2]", "space.yaml: a search space must be a map of parameters"},
      {"", "space.yaml: the search space is empty"},
      {"x: {type: float, low: 0", "space.yaml:1: malformed YAML"},
  };
  for (const auto& c : cases) {
    EXPECT_NE(parse_error(c.yaml).find(c.expected), std::string::npos)
        << "yaml:\n"
        << c.yaml << "\nmessage: " << parse_error(c.yaml) << "\nexpected: " << c.expected;
  }
}

TEST(SearchSpace_Unit, ErrorsAreConfigErrors) {
  EXPECT_THROW(parse_search_space("x: 1", "s"), ConfigError);
  EXPECT_THROW(Param::floating(1, 0), std::invalid_argument);
  EXPECT_THROW(Param::integer(0, 1, 0), std::invalid_argument);
  EXPECT_THROW(Param::categorical({}), std::invalid_argument);
}

TEST(SearchSpace_Unit, LoadsFilesAndNamesAMissingOne) {
  const auto path = std::filesystem::temp_directory_path() / "rl_search_space_test.yaml";
  {
    std::ofstream out(path);
    out << "x: {type: float, low: 0, high: 1}\ny: {type: float, low: 2, high: 1}\n";
  }
  try {
    load_search_space(path);
    ADD_FAILURE() << "no error";
  } catch (const SearchSpaceError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string() + ":2: y:"), std::string::npos)
        << error.what();
  }
  std::filesystem::remove(path);
  try {
    load_search_space(path);
    ADD_FAILURE() << "no error";
  } catch (const SearchSpaceError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

TEST(SearchSpace_Unit, SetArgumentsReadBackThroughConfig) {
  EXPECT_EQ(set_argument("alpha.start", 0.1), "alpha.start=0.1");
  EXPECT_EQ(set_argument("lr", 1e-5), "lr=1e-05");
  EXPECT_EQ(set_argument("episodes", 2000), "episodes=2000");
  EXPECT_EQ(set_argument("double_dqn", true), "double_dqn=true");
  EXPECT_EQ(set_argument("tie_break", "random"), "tie_break=random");
  EXPECT_EQ(set_argument("hidden", json::array({64, 64})), "hidden=64,64");
  EXPECT_EQ(set_arguments({{"b", 1}, {"a", false}}), (std::vector<std::string>{"a=false", "b=1"}));
  EXPECT_THROW(format_value(json::object()), std::invalid_argument);

  // The app's own parser reads every rendering back to the same value.
  double alpha = 0.0;
  double lr = 0.0;
  int episodes = 0;
  bool double_dqn = false;
  std::string tie_break;
  std::vector<int> hidden;
  Config config("test");
  config.bind("alpha.start", &alpha, "");
  config.bind("lr", &lr, "");
  config.bind("episodes", &episodes, "");
  config.bind("double_dqn", &double_dqn, "");
  config.bind("tie_break", &tie_break, "");
  config.bind("hidden", &hidden, "");
  const double odd = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  const Params params{{"alpha.start", odd},    {"lr", 1e-5},
                      {"episodes", 2000},      {"double_dqn", true},
                      {"tie_break", "random"}, {"hidden", json::array({64, 64})}};
  for (const auto& argument : set_arguments(params)) config.set(argument);
  EXPECT_EQ(alpha, odd);
  EXPECT_EQ(lr, 1e-5);
  EXPECT_EQ(episodes, 2000);
  EXPECT_TRUE(double_dqn);
  EXPECT_EQ(tie_break, "random");
  EXPECT_EQ(hidden, (std::vector<int>{64, 64}));
}

}  // namespace
}  // namespace rl::study
