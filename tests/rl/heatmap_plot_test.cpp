// Heatmap figures: one colour scale for every panel, values readable in their
// cells, and a title that stays inside the picture however long it is.
#include <gtest/gtest.h>

#include "rl/plot.hpp"
#include "rl/render/canvas.hpp"
#include "tests/support/scratch.hpp"

namespace rl {
namespace {

bool is(const RgbFrame& frame, int x, int y, Color color) {
  const std::uint8_t* p = frame.at(x, y);
  return p[0] == color.r && p[1] == color.g && p[2] == color.b;
}

/// Columns of the band y0..y1 that hold any pixel but white.
std::pair<int, int> inked_columns(const RgbFrame& frame, int y0, int y1) {
  int first = frame.width, last = -1;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      if (!is(frame, x, y, colors::kWhite)) first = std::min(first, x), last = std::max(last, x);
    }
  }
  return {first, last};
}

TEST(HeatmapPlot_Unit, PanelsShareOneScaleAndTheTitleFits) {
  const auto path = testing::scratch_path("heatmap_plot", "q_table.png");
  Eigen::MatrixXd low = Eigen::MatrixXd::Zero(4, 4), high = Eigen::MatrixXd::Zero(4, 4);
  high(3, 2) = 0.5;  // the largest value of both panels
  low(0, 0) = 0.25;
  const std::string title(160, 'W');  // far wider than the figure at its natural size
  save_heatmaps(path, {title, {{"Q(s, Left)", low}, {"Q(s, Down)", high}}, 2});
  const RgbFrame frame = read_png(path);
  // 4 x 4 cells of 100 pixels, two panels side by side, the colour bar beside them.
  EXPECT_EQ(frame.width, 24 * 2 + 2 * 400 + 28 + 90);
  EXPECT_EQ(frame.height, 44 + 26 + 400 + 24);
  // Viridis's ends: the largest value is yellow, a zero of either panel purple;
  // the left panel's 0.25 is the scale's middle (teal), not its top.
  const int top = 44 + 26;
  const auto cell_colour = [&](int panel, int row, int col) {
    const std::uint8_t* p = frame.at(24 + panel * 428 + col * 100 + 8, top + row * 100 + 8);
    return Color{p[0], p[1], p[2]};
  };
  const Color yellow = cell_colour(1, 3, 2), purple = cell_colour(0, 3, 3),
              middle = cell_colour(0, 0, 0);
  EXPECT_GT(yellow.r, 240);
  EXPECT_GT(yellow.g, 220);
  EXPECT_LT(purple.g, 10);
  EXPECT_NEAR(middle.r, 33, 3);
  EXPECT_NEAR(middle.g, 145, 3);
  // Each cell's value is written in it, centred: ink in the cell's middle.
  int inked = 0;
  for (int dy = -6; dy <= 6; ++dy) {
    for (int dx = -16; dx <= 16; ++dx) {
      inked += !is(frame, 24 + 50 + dx, top + 50 + dy, middle);
    }
  }
  EXPECT_GT(inked, 20);
  // The long title is shrunk to fit: its ink stays off the picture's edges.
  const auto [first, last] = inked_columns(frame, 0, 44);
  EXPECT_GE(first, 20);
  EXPECT_LE(last, frame.width - 20);
  EXPECT_GT(last - first, frame.width / 2);
}

TEST(HeatmapPlot_Unit, RefusesPanelsOfDifferentShapes) {
  const auto path = testing::scratch_path("heatmap_plot", "bad.png");
  EXPECT_THROW(save_heatmaps(path, {"t", {}, 2}), std::invalid_argument);
  EXPECT_THROW(
      save_heatmaps(
          path, {"t", {{"a", Eigen::MatrixXd::Zero(2, 2)}, {"b", Eigen::MatrixXd::Zero(3, 2)}}, 2}),
      std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace rl
