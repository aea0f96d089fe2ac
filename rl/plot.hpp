#pragma once
// PNG plots, headless: learning curves and grid-world policies drawn with
// MathGL, annotated heatmaps with Cairo. Each function writes its file atomically and throws
// std::runtime_error naming the file if it cannot.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace rl {

/// One line of a line plot.
struct Series {
  std::string label;  ///< empty: not in the legend (a confidence band's edge)
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "b";  ///< MathGL pen: colour letter, then optional width digit
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  /// Room on both sides of the x range (5 %), so markers at its ends are
  /// drawn whole: for scatter plots.
  bool pad_x = false;
  /// A logarithmic y axis (values <= 0 are left out): growth, such as equity.
  bool log_y = false;
};

void save_line_plot(const std::filesystem::path& path, const LinePlot& plot);

/// Line plots stacked in one picture (an equity curve over its drawdown; give
/// the panels series over the same x values to line them up): panel i gets
/// heights[i] of the height; the panels' own titles are not drawn, `title`
/// is, and only the last panel's x label.
struct StackedPlot {
  std::string title;
  std::vector<LinePlot> panels;
  std::vector<double> heights;
};
void save_stacked_plot(const std::filesystem::path& path, const StackedPlot& plot);

/// Vertical bars in groups (folds), one bar per series in each group, with
/// a legend of the series beside the plot: values(series, group).
struct GroupedBarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> groups;
  std::vector<std::string> series;
  Eigen::MatrixXd values;
};
void save_grouped_bar_chart(const std::filesystem::path& path, const GroupedBarChart& chart);

/// Horizontal bars, one per label, the first at the top, each with its value
/// written beside it (a ranking: parameter importances).
struct BarChart {
  std::string title;
  std::string value_label;  ///< the x axis
  std::vector<std::string> labels;
  std::vector<double> values;  ///< >= 0
};
void save_bar_chart(const std::filesystem::path& path, const BarChart& chart);

/// One panel of a heatmap figure: values[row][col], row 0 drawn at the top, each
/// cell labelled with its value.
struct Heatmap {
  std::string title;
  Eigen::MatrixXd values;
};

/// Heatmaps of one shape under one title, in a grid of `columns` columns, all
/// on one colour scale (so that the panels compare) shown by one colour bar at
/// the right. Drawn with Cairo (rl/heatmap_plot.cpp).
struct HeatmapFigure {
  std::string title;
  std::vector<Heatmap> panels;
  int columns = 2;
};
void save_heatmaps(const std::filesystem::path& path, const HeatmapFigure& figure);

/// A grid world: each tile letter in `tiles` gets a fixed colour (S start, F free,
/// H hole, G goal, W wall; other letters grey), and cells with a direction in
/// `arrows` (0 left, 1 down, 2 right, 3 up; -1 none) get an arrow.
void save_grid_policy(const std::filesystem::path& path, const std::string& title,
                      const std::vector<std::string>& tiles, const std::vector<int>& arrows);

/// A policy over a 2-D continuous state: the action chosen in each cell of a
/// grid over [x_min, x_max] x [y_min, y_max] (actions(row, col), row 0 at
/// y_min), each action in its own colour with a legend, and optionally a path
/// drawn over it (a trajectory in the same coordinates).
struct ActionMap {
  std::string title;
  std::string x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  Eigen::MatrixXi actions;
  std::vector<std::string> action_names;
  std::vector<double> path_x, path_y;
};
void save_action_map(const std::filesystem::path& path, const ActionMap& map);

/// MathGL draws with OpenMP threads, and every process that loads it starts
/// OpenMP's thread pool. A process forked from such a one inherits the pool's
/// bookkeeping but not its threads, and would wait for them forever: it must
/// draw with one thread. Call this first thing in a forked child.
void draw_with_one_thread();

}  // namespace rl
