#pragma once
// Frames of the grid worlds (Level-Based Foraging, CoopGoal), in lbforaging
// 2.0's layout (its rendering.py): cells of 50 pixels between 1-pixel black
// lines on white, so a frame is 1 + cols * 51 pixels wide and 1 + rows * 51
// high, and a level badge (a white hexagon with the level in bold) in each
// cell's lower right quarter. lbforaging draws apple and robot icons; here
// the food is a drawn apple and each agent a disc in its own colour with its
// index, so that a sheet of frames shows who went where.

#include <utility>
#include <vector>

#include "rl/render/canvas.hpp"

namespace rl {

class GridPicture {
 public:
  static constexpr int kCell = 50;
  static constexpr int kPitch = kCell + 1;

  GridPicture(int rows, int cols);

  /// Paints the inside of a cell.
  void fill_cell(int row, int col, Color color);
  /// A red apple filling the cell.
  void apple(int row, int col);
  /// Every agent at its cell (row, col), in index order; agents sharing a
  /// cell are drawn side by side.
  void agents(const std::vector<std::pair<int, int>>& cells);
  /// lbforaging's level badge.
  void badge(int row, int col, int level);
  /// A flag: the goal.
  void flag(int row, int col);

  RgbFrame frame();

 private:
  double left(int col) const { return col * kPitch + 1; }
  double top(int row) const { return row * kPitch + 1; }
  void draw_lines();

  int rows_, cols_;
  Canvas canvas_;
};

/// Agent k's colour (Matplotlib's tab10 without its red, which is the food's).
Color agent_color(int agent);

}  // namespace rl
