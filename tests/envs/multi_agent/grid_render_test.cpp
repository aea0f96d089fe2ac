// The grid worlds' frames: lbforaging's layout (cells of 50 pixels between
// 1-pixel black lines), each thing drawn in its own cell.
#include <gtest/gtest.h>

#include "envs/multi_agent/coop_goal.hpp"
#include "envs/multi_agent/grid_picture.hpp"
#include "envs/multi_agent/level_based_foraging.hpp"
#include "envs/multi_agent/message_channel.hpp"

namespace rl {
namespace {

constexpr int kPitch = GridPicture::kPitch;

bool is(const RgbFrame& frame, int x, int y, Color color) {
  const std::uint8_t* p = frame.at(x, y);
  return p[0] == color.r && p[1] == color.g && p[2] == color.b;
}

/// A point of cell (row, col), `dx`, `dy` pixels from its centre.
std::pair<int, int> in_cell(int row, int col, int dx = 0, int dy = 0) {
  return {col * kPitch + 26 + dx, row * kPitch + 26 + dy};
}

bool cell_is(const RgbFrame& frame, int row, int col, Color color, int dx = 0, int dy = 0) {
  const auto [x, y] = in_cell(row, col, dx, dy);
  return is(frame, x, y, color);
}

bool reddish(const RgbFrame& frame, int row, int col) {
  const auto [x, y] = in_cell(row, col, 0, 3);
  const std::uint8_t* p = frame.at(x, y);
  return p[0] > 150 && p[1] < 80 && p[2] < 80;
}

TEST(GridRender_Unit, ForagingIsDrawnInLbforagingsLayout) {
  ForagingParams params;
  params.rows = 6, params.cols = 7;
  LevelBasedForaging env(params);
  env.reset(3);
  // Player 0 at (1, 1) level 2, player 1 at (4, 5) level 1; food of level 3 at (2, 3).
  std::vector<double> state = {1, 1, 2, 4, 5, 1};
  state.resize(6 + 6 * 7, 0.0);
  state[6 + 2 * 7 + 3] = 3;
  env.set_state(state);
  const RgbFrame frame = env.render();
  ASSERT_EQ(frame.width, 1 + 7 * kPitch);
  ASSERT_EQ(frame.height, 1 + 6 * kPitch);
  // The grid lines, around every cell; white inside an empty one.
  for (int k = 0; k <= 6; ++k) EXPECT_TRUE(is(frame, 10, k * kPitch, colors::kBlack)) << k;
  for (int k = 0; k <= 7; ++k) EXPECT_TRUE(is(frame, k * kPitch, 10, colors::kBlack)) << k;
  EXPECT_TRUE(cell_is(frame, 0, 0, colors::kWhite));
  EXPECT_TRUE(cell_is(frame, 5, 6, colors::kWhite));
  // Each player a disc of its colour (left of the index drawn on it).
  EXPECT_TRUE(cell_is(frame, 1, 1, agent_color(0), -10));
  EXPECT_TRUE(cell_is(frame, 4, 5, agent_color(1), -10));
  EXPECT_TRUE(reddish(frame, 2, 3));
  EXPECT_FALSE(reddish(frame, 1, 1));
  // Level badges: white in the lower right quarter of the food's and players' cells.
  EXPECT_TRUE(cell_is(frame, 2, 3, colors::kWhite, 12 - 6, 12));
  EXPECT_TRUE(cell_is(frame, 1, 1, colors::kWhite, 12 - 6, 12));
}

TEST(GridRender_Unit, CoopGoalShowsWallsGoalAndAgentsOnOneCell) {
  CoopGoalParams params;
  params.map = "..#/.../...";
  CoopGoal env(params);
  env.reset(0);
  // Both agents on the goal at (2, 1): drawn side by side.
  env.set_state({2, 1, 2, 1, 2, 1, 0, 0});
  const RgbFrame frame = env.render();
  ASSERT_EQ(frame.width, 1 + 3 * kPitch);
  ASSERT_EQ(frame.height, 1 + 3 * kPitch);
  EXPECT_TRUE(cell_is(frame, 0, 2, Color{64, 64, 64}));
  EXPECT_TRUE(cell_is(frame, 0, 0, colors::kWhite));
  EXPECT_TRUE(cell_is(frame, 2, 1, agent_color(0), -12, 8));
  EXPECT_TRUE(cell_is(frame, 2, 1, agent_color(1), 12, 8));
  EXPECT_TRUE(cell_is(frame, 2, 1, Color{200, 235, 200}, 0, 22));  // the goal's cell
  // A message channel shows the env it wraps.
  auto inner = std::make_unique<CoopGoal>(params);
  MessageChannel channel(std::move(inner), 4);
  channel.reset(0);
  EXPECT_EQ(channel.render().pixels,
            dynamic_cast<const CoopGoal&>(channel.inner()).render().pixels);
}

}  // namespace
}  // namespace rl
