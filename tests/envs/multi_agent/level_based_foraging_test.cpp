// Level-Based Foraging against lbforaging 2.0.0 itself: every case in
// lbforaging_2_0_reference.json was recorded once by running lbforaging's own
// ForagingEnv (commit 79f383b, numpy 1.24.2) — seeded resets and 30-step
// episodes of four IDs, a 50-step episode, a crowded field, resets of one env
// in a row, and hand-set states for each rule (swaps, collisions, a chain that
// leaves two players on one cell, invalid actions, loads split by level, a
// failed load's penalty, partial sight at the edges, the keywords) — and is
// replayed here step by step: observations, rewards (bit for bit), ends and
// positions.
#include "envs/multi_agent/level_based_foraging.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "envs/registry.hpp"
#include "rl/multi_agent_env_checker.hpp"

namespace rl {
namespace {

using nlohmann::json;

json reference_cases() {
  std::ifstream in(std::string(RL_ENVS_TEST_DIR) + "/multi_agent/lbforaging_2_0_reference.json");
  return json::parse(in).at("cases");
}

std::vector<std::vector<int>> observations_of(const MultiAgentEnv& env) {
  std::vector<std::vector<int>> rows;
  for (Eigen::Index i = 0; i < env.observations().rows(); ++i) {
    std::vector<int> row;
    for (Eigen::Index k = 0; k < env.observations().cols(); ++k) {
      const float v = env.observations()(i, k);
      EXPECT_EQ(v, static_cast<float>(static_cast<int>(v))) << "observations are whole numbers";
      row.push_back(static_cast<int>(v));
    }
    rows.push_back(row);
  }
  return rows;
}

/// [[row, col, level], ...] of the players, and of the food in row-major order.
void expect_layout(const LevelBasedForaging& env, const json& call, const std::string& where) {
  std::vector<std::vector<int>> players, food;
  for (int i = 0; i < env.num_agents(); ++i) {
    players.push_back({env.player_row(i), env.player_col(i), env.player_level(i)});
  }
  for (int r = 0; r < env.params().rows; ++r) {
    for (int c = 0; c < env.params().cols; ++c) {
      if (env.food(r, c) > 0) food.push_back({r, c, env.food(r, c)});
    }
  }
  EXPECT_EQ(players, call.at("players").get<std::vector<std::vector<int>>>()) << where;
  EXPECT_EQ(food, call.at("food").get<std::vector<std::vector<int>>>()) << where;
}

TEST(LevelBasedForaging_Reference, ReplaysLbforagingsOwnEpisodes) {
  const json cases = reference_cases();
  ASSERT_GE(cases.size(), 50u);
  int steps_compared = 0;
  for (const auto& test_case : cases) {
    const std::string name = test_case.at("name");
    Kwargs kwargs;
    for (const auto& [key, value] : test_case.at("kwargs").items()) kwargs[key] = value;
    auto made = make_multi_agent(test_case.at("env_id"), kwargs);
    auto& env = dynamic_cast<LevelBasedForaging&>(*made);
    int index = 0;
    for (const auto& call : test_case.at("calls")) {
      const std::string where = name + ", call " + std::to_string(index++);
      if (call.contains("reset")) {
        const auto seed = call.at("reset");
        env.reset(seed.is_null() ? std::nullopt
                                 : std::optional<std::uint64_t>(seed.get<std::uint64_t>()));
      } else if (call.contains("set")) {
        std::vector<double> state;
        for (const auto& p : call.at("set").at("players")) {
          for (int v : p) state.push_back(v);
        }
        for (int v : call.at("set").at("field")) state.push_back(v);
        env.set_state(state);
      } else {
        // lbforaging keeps stepping after the end (terminated stays true);
        // here that is ResetNeeded, so the replay ends with the episode.
        if (env.needs_reset()) break;
        const auto status = env.step(call.at("step").get<std::vector<int>>());
        if (call.contains("rewards")) {
          ++steps_compared;
          const auto rewards = call.at("rewards").get<std::vector<double>>();
          for (std::size_t i = 0; i < rewards.size(); ++i) {
            EXPECT_EQ(env.rewards()[static_cast<Eigen::Index>(i)], rewards[i]) << where;
          }
          EXPECT_EQ(status.terminated, call.at("terminated").get<bool>()) << where;
          EXPECT_FALSE(status.truncated) << where;
        }
      }
      if (call.contains("obs")) {
        EXPECT_EQ(observations_of(env), call.at("obs").get<std::vector<std::vector<int>>>())
            << where;
      }
      if (call.contains("players")) expect_layout(env, call, where);
    }
  }
  EXPECT_GT(steps_compared, 900);  // 962 recorded steps before the episodes end
}

TEST(LevelBasedForaging_Unit, IdsGiveTheRegisteredKeywords) {
  auto coop = make_multi_agent("Foraging-8x8-2p-2f-coop-v3");
  const auto& lbf = dynamic_cast<LevelBasedForaging&>(*coop);
  EXPECT_EQ(lbf.num_agents(), 2);
  EXPECT_EQ(lbf.params().rows, 8);
  EXPECT_TRUE(lbf.params().force_coop);
  EXPECT_EQ(lbf.params().sight, 8);
  EXPECT_EQ(lbf.params().max_episode_steps, 50);
  EXPECT_EQ(lbf.observation_space().size(), 3 * 2 + 3 * 2);
  auto partial = make_multi_agent("Foraging-2s-10x10-3p-3f-v3");
  const auto& sighted = dynamic_cast<LevelBasedForaging&>(*partial);
  EXPECT_EQ(sighted.params().sight, 2);
  EXPECT_EQ(sighted.num_agents(), 3);
  EXPECT_FALSE(sighted.params().force_coop);
  EXPECT_EQ(sighted.observation_space().size(), 3 * 3 + 3 * 3);
  EXPECT_THROW(make_multi_agent("Foraging-8x8-2p-2f-v2"), std::invalid_argument);
  for (const char* not_an_id :
       {"Foraging-8x8-2p-2f-coop", "Foraging-s-8x8-2p-2f-v3", "Foraging-8x-2p-2f-v3",
        "Foraging-8x8-2p-2f-coop-v3 ", "Foraging-2s-8x8-2p-f-v3", "Foraging-8x8-2p-2f-v33"}) {
    EXPECT_THROW(make_multi_agent(not_an_id), std::invalid_argument) << not_an_id;
  }
  // An ID of twenty thousand digits (the fuzzer's find: the regex that read
  // IDs overflowed the stack) is read in one pass and refused by its field.
  const std::string long_id = "Foraging-" + std::string(20'000, '8') + "x9-22p-41f-v3";
  EXPECT_THROW(make_multi_agent(long_id), std::invalid_argument);
  EXPECT_THROW(make_multi_agent("Foraging-8x8-2p-2f-v3", {{"playres", "3"}}),
               std::invalid_argument);
  EXPECT_THROW(make_multi_agent("Foraging-8x8-2p-2f-v3", {{"field_size", "8by8"}}),
               std::invalid_argument);
  EXPECT_THROW(make("Foraging-8x8-2p-2f-v3"), std::invalid_argument);
  EXPECT_THROW(make_multi_agent("Foraging-3x3-9p-1f-v3"), std::invalid_argument) << "no room";
  // Sides past an int, or whose product is: refused by name, not wrapped (found by fuzzing).
  for (const std::string id :
       {"Foraging-22222222222x5252-5p-3f-v3", "Foraging-99999x99999-2p-1f-v3"}) {
    try {
      make_multi_agent(id);
      ADD_FAILURE() << id << " was built";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("field"), std::string::npos) << error.what();
    }
  }
  EXPECT_THROW(make_multi_agent("Foraging-7x8-2p-2f-v3", {{"sight", "2128180619"}}),
               std::invalid_argument);
}

TEST(LevelBasedForaging_Unit, FoodIsSpacedOffTheBorderAndMasksAreTheValidActions) {
  auto made = make_multi_agent("Foraging-10x10-3p-3f-v3");
  auto& env = dynamic_cast<LevelBasedForaging&>(*made);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    env.reset(seed);
    std::vector<std::pair<int, int>> food;
    for (int r = 0; r < 10; ++r) {
      for (int c = 0; c < 10; ++c) {
        if (env.food(r, c) == 0) continue;
        EXPECT_TRUE(r >= 1 && r <= 8 && c >= 1 && c <= 8) << "seed " << seed;
        for (const auto& [r2, c2] : food) EXPECT_GE(std::abs(r - r2) + std::abs(c - c2), 3);
        food.emplace_back(r, c);
      }
    }
    const auto masks = env.action_masks();
    for (int i = 0; i < 3; ++i) {
      const int r = env.player_row(i), c = env.player_col(i);
      EXPECT_EQ(masks(i, LevelBasedForaging::kNorth), r > 0 && env.food(r - 1, c) == 0);
      EXPECT_EQ(masks(i, LevelBasedForaging::kWest), c > 0 && env.food(r, c - 1) == 0);
      EXPECT_EQ(masks(i, LevelBasedForaging::kNone), 1);
    }
  }
}

TEST(LevelBasedForaging_Unit, TruncateAtLimitReportsTheLimitAsTruncation) {
  for (bool truncate : {false, true}) {
    auto env = make_multi_agent("Foraging-8x8-2p-2f-coop-v3",
                                {{"truncate_at_limit", truncate ? "true" : "false"}});
    env->reset(0);
    MultiAgentStepStatus status;
    int steps = 0;
    while (!status.done()) status = env->step({0, 0}), ++steps;
    EXPECT_EQ(steps, 50);
    EXPECT_EQ(status.terminated, !truncate);
    EXPECT_EQ(status.truncated, truncate);
  }
}

TEST(LevelBasedForaging_Unit, PassesTheMultiAgentChecker) {
  for (const char* id : {"Foraging-8x8-2p-2f-coop-v3", "Foraging-2s-10x10-3p-3f-v3"}) {
    const auto results = check_multi_agent_env([&] { return make_multi_agent(id); }, 3);
    for (const auto& r : results) {
      EXPECT_EQ(r.status, CheckResult::Status::kPass) << id << ": " << r.name << " " << r.detail;
    }
  }
}

}  // namespace
}  // namespace rl
