// FrozenLake against Gymnasium's rules (gymnasium/envs/toy_text/frozen_lake.py):
// the transition table of every map/slippery combination, hand-checked entries of
// env.P, sampling that follows the table, determinism and the episode protocol.
#include "envs/toy_text/frozen_lake.hpp"

#include <gtest/gtest.h>

#include "envs/registry.hpp"

namespace rl {
namespace {

// The rules, written out independently of the env's code: the cell reached from
// (row, col) by `direction` (0 Left, 1 Down, 2 Right, 3 Up), clamped to the map.
int neighbour(int s, int direction, int rows, int cols) {
  static const int kRowStep[] = {0, 1, 0, -1};
  static const int kColStep[] = {-1, 0, 1, 0};
  const int r = std::clamp(s / cols + kRowStep[direction], 0, rows - 1);
  const int c = std::clamp(s % cols + kColStep[direction], 0, cols - 1);
  return r * cols + c;
}

struct Case {
  const char* id;
  bool slippery;
};

class TransitionTable_Reference : public ::testing::TestWithParam<Case> {};

TEST_P(TransitionTable_Reference, FollowsGymnasiumsRules) {
  const Case c = GetParam();
  auto env = make(c.id, {{"is_slippery", c.slippery ? "true" : "false"}});
  const auto& lake = dynamic_cast<const FrozenLake&>(env->unwrapped());
  const TabularModel& model = *env->model();
  const int rows = lake.rows(), cols = lake.cols();
  ASSERT_EQ(model.num_states, rows * cols);
  ASSERT_EQ(model.num_actions, 4);
  EXPECT_DOUBLE_EQ(model.initial_distribution[0], 1.0);

  for (int s = 0; s < model.num_states; ++s) {
    const char tile = lake.tile(s);
    for (int a = 0; a < 4; ++a) {
      const auto& outcomes = model.outcomes(s, a);
      if (tile == 'G' || tile == 'H') {
        ASSERT_EQ(outcomes.size(), 1u);
        EXPECT_EQ(outcomes[0].next_state, s);
        EXPECT_EQ(outcomes[0].reward, 0.0);
        EXPECT_TRUE(outcomes[0].terminated);
        continue;
      }
      const std::vector<int> directions =
          c.slippery ? std::vector<int>{(a + 3) % 4, a, (a + 1) % 4} : std::vector<int>{a};
      ASSERT_EQ(outcomes.size(), directions.size()) << "state " << s << " action " << a;
      double total = 0;
      for (std::size_t i = 0; i < directions.size(); ++i) {
        const int next = neighbour(s, directions[i], rows, cols);
        const char next_tile = lake.tile(next);
        EXPECT_EQ(outcomes[i].next_state, next) << "state " << s << " action " << a;
        EXPECT_EQ(outcomes[i].reward, next_tile == 'G' ? 1.0 : 0.0);
        EXPECT_EQ(outcomes[i].terminated, next_tile == 'G' || next_tile == 'H');
        EXPECT_DOUBLE_EQ(outcomes[i].probability, c.slippery ? 1.0 / 3.0 : 1.0);
        total += outcomes[i].probability;
      }
      EXPECT_NEAR(total, 1.0, 1e-12);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllMaps, TransitionTable_Reference,
                         ::testing::Values(Case{"FrozenLake-v1", false},
                                           Case{"FrozenLake-v1", true},
                                           Case{"FrozenLake8x8-v1", false},
                                           Case{"FrozenLake8x8-v1", true}));

TEST(FrozenLake_Reference, HandCheckedEntriesOfEnvP) {
  auto env = make("FrozenLake-v1");
  const auto& p = *env->model();
  // Gymnasium: P[14][2] == [(1/3, 14, 0.0, False), (1/3, 15, 1.0, True), (1/3, 10, 0.0, False)]
  const auto& right_of_14 = p.outcomes(14, FrozenLake::kRight);
  ASSERT_EQ(right_of_14.size(), 3u);
  EXPECT_EQ(right_of_14[0].next_state, 14);
  EXPECT_EQ(right_of_14[1].next_state, 15);
  EXPECT_EQ(right_of_14[1].reward, 1.0);
  EXPECT_TRUE(right_of_14[1].terminated);
  EXPECT_EQ(right_of_14[2].next_state, 10);
  EXPECT_EQ(right_of_14[0].probability, 1.0 / 3.0);
  // P[0][0] (Left from the start): Up -> 0, Left -> 0, Down -> 4.
  const auto& left_of_0 = p.outcomes(0, FrozenLake::kLeft);
  EXPECT_EQ(left_of_0[0].next_state, 0);
  EXPECT_EQ(left_of_0[1].next_state, 0);
  EXPECT_EQ(left_of_0[2].next_state, 4);
}

TEST(FrozenLake_Reference, SamplingFollowsTheTable) {
  FrozenLakeParams params;
  params.desc = FrozenLake::map_4x4();
  FrozenLake lake(params);
  lake.reset(11);
  std::map<int, int> counts;
  const int n = 30000;
  for (int i = 0; i < n; ++i) {
    lake.set_state({6});
    ++counts[lake.step(FrozenLake::kLeft).observation];
    lake.reset();
  }
  // From 6, Left slips to Down (10), Left (5, a hole) or Up (2), a third each.
  ASSERT_EQ(counts.size(), 3u);
  for (int next : {10, 5, 2}) EXPECT_NEAR(counts[next], n / 3.0, 400) << "next state " << next;
}

TEST(FrozenLake_Reference, SuccessRateAndRewardScheduleKeywords) {
  auto env = make("FrozenLake-v1", {{"success_rate", "0.8"}, {"reward_schedule", "10,-1,-0.01"}});
  const auto& outcomes = env->model()->outcomes(14, FrozenLake::kRight);
  EXPECT_NEAR(outcomes[0].probability, 0.1, 1e-12);
  EXPECT_NEAR(outcomes[1].probability, 0.8, 1e-12);
  EXPECT_EQ(outcomes[1].reward, 10.0);
  EXPECT_EQ(env->model()->outcomes(4, FrozenLake::kRight)[1].reward, -1.0);  // into hole 5
  EXPECT_EQ(outcomes[0].reward, -0.01);
}

TEST(FrozenLake_Reference, SameSeedSameEpisodesDifferentSeedsDiffer) {
  auto play = [](std::uint64_t seed) {
    auto env = make_env<int, int>("FrozenLake8x8-v1");
    std::vector<int> trajectory{env->reset(seed)};
    for (int i = 0; i < 500; ++i) {
      const auto step = env->step(i % 4);
      trajectory.push_back(step.observation);
      if (step.done()) trajectory.push_back(env->reset());
    }
    return trajectory;
  };
  EXPECT_EQ(play(5), play(5));
  EXPECT_NE(play(5), play(6));
}

TEST(FrozenLake_Unit, ProtocolErrors) {
  auto env = make_env<int, int>("FrozenLake-v1", {{"is_slippery", "false"}});
  EXPECT_THROW(env->step(0), ResetNeeded);
  env->reset(0);
  EXPECT_THROW(env->step(4), std::invalid_argument);
  EXPECT_THROW(env->step(-1), std::invalid_argument);
  env->step(FrozenLake::kDown);
  EXPECT_TRUE(env->step(FrozenLake::kRight).terminated);  // hole at 5
  EXPECT_THROW(env->step(0), ResetNeeded);
  EXPECT_THROW(env->set_state({16}), std::invalid_argument);
  EXPECT_THROW(env->set_state({1.5}), std::invalid_argument);
}

TEST(FrozenLake_Unit, RejectsBadMaps) {
  FrozenLakeParams params;
  params.desc = {"SFF", "FH"};
  EXPECT_THROW(FrozenLake{params}, std::invalid_argument);
  params.desc = {"SFX", "FHG"};
  EXPECT_THROW(FrozenLake{params}, std::invalid_argument);
  params.desc = {"FFF", "FHG"};
  EXPECT_THROW(FrozenLake{params}, std::invalid_argument);
  params.desc = {"SF", "FG"};
  params.success_rate = 1.5;
  EXPECT_THROW(FrozenLake{params}, std::invalid_argument);
}

TEST(RandomMap_Reference, IsGymnasiumsMapForTheSameSeed) {
  // gymnasium.envs.toy_text.frozen_lake.generate_random_map(size, p, seed), run
  // with Debian 12's numpy 1.24.
  numpy::Generator three(3);
  EXPECT_EQ(generate_random_map(8, 0.8, three),
            (std::vector<std::string>{"SFHFFFFF", "FFFFFFFH", "FFFFFHFF", "HFFFFFFF", "FHFFFFFF",
                                      "HFFHFFHF", "HFFFFFHF", "FFFFFFFG"}));
  numpy::Generator eleven(11);
  EXPECT_EQ(generate_random_map(5, 0.5, eleven),
            (std::vector<std::string>{"SFHHF", "FFFHF", "FHFHF", "FFFFH", "HFFFG"}));
}

TEST(FrozenLake_Reference, ASeededSlipperyEpisodeSlidesAsGymnasiums) {
  // Slippery 4x4, reset(seed=42), then these actions until the episode ends:
  // Gymnasium's states, computed line by line with numpy 1.24.
  FrozenLakeParams params;
  params.desc = FrozenLake::map_4x4();
  FrozenLake env(params);
  std::vector<int> states{env.reset(42)};
  for (int action : {1, 2, 2, 1, 1, 2, 1, 2, 0, 3, 2, 1, 1, 2, 2, 1}) {
    const auto step = env.step(action);
    states.push_back(step.observation);
    if (step.done()) break;
  }
  EXPECT_EQ(states, (std::vector<int>{0, 4, 0, 0, 0, 1, 1, 2, 6, 5}));
}

TEST(RandomMap_Unit, RefusesASizeOutOfRangeAndAPTooLowToLeaveAPath) {
  numpy::Generator rng(5);
  // 2,166,661 was the fuzzer's find: its map would have taken 4.7 TB.
  for (int size : {1, kMaxRandomMapSize + 1, 2'166'661}) {
    EXPECT_THROW(generate_random_map(size, 0.8, rng), std::invalid_argument) << size;
  }
  // Gymnasium would draw 8 x 8 maps with 5 % frozen tiles for ever.
  try {
    generate_random_map(8, 0.05, rng);
    ADD_FAILURE() << "a map with a path at p = 0.05";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("had no path from S to G; raise p"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(generate_random_map(kMaxRandomMapSize, 0.8, rng).size(),
            static_cast<std::size_t>(kMaxRandomMapSize));
}

TEST(RandomMap_Unit, AlwaysHasAPathAndFollowsP) {
  numpy::Generator rng(9);
  int holes = 0, tiles = 0;
  for (int i = 0; i < 200; ++i) {
    const auto map = generate_random_map(8, 0.7, rng);
    ASSERT_TRUE(has_path_to_goal(map));
    ASSERT_EQ(map.front().front(), 'S');
    ASSERT_EQ(map.back().back(), 'G');
    for (const auto& row : map) {
      for (char c : row) holes += c == 'H', tiles += 1;
    }
  }
  // Rejection of maps without a path removes some hole-heavy maps, so the share of
  // holes is a little under 1 - p.
  EXPECT_GT(static_cast<double>(holes) / tiles, 0.2);
  EXPECT_LT(static_cast<double>(holes) / tiles, 0.3);
  EXPECT_FALSE(has_path_to_goal({"SH", "HG"}));
  EXPECT_TRUE(has_path_to_goal({"SF", "HG"}));
}

}  // namespace
}  // namespace rl
