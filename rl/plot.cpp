#include "rl/plot.hpp"

#include <fmt/format.h>
#include <mgl2/mgl.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "rl/files.hpp"

namespace rl {
namespace {

// MathGL reads '_' and '^' in text as TeX sub- and superscripts.
std::string plain(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '^' || c == '\\' || c == '{' || c == '}') out += '\\';
    out += c;
  }
  return out;
}

// A title too wide for the picture (about 60 characters at the titles' size)
// goes on two lines, broken at the ", " nearest its middle if both lines then
// fit, or else at the space nearest the middle.
std::string fitted_title(const std::string& title) {
  constexpr std::size_t kMaxChars = 60;
  if (title.size() <= kMaxChars) return plain(title);
  const auto nearest_middle = [&](const std::string& separator) {
    std::size_t best = std::string::npos;
    for (std::size_t at = title.find(separator); at != std::string::npos;
         at = title.find(separator, at + 1)) {
      const auto distance = [&](std::size_t i) {
        return i > title.size() / 2 ? i - title.size() / 2 : title.size() / 2 - i;
      };
      if (best == std::string::npos || distance(at) < distance(best)) best = at;
    }
    return best;
  };
  // At a comma only if both lines then fit; a comma far from the middle
  // would leave one line as long as the title was.
  if (const auto comma = nearest_middle(", "); comma != std::string::npos &&
                                               comma + 1 <= kMaxChars &&
                                               title.size() - comma - 2 <= kMaxChars) {
    return plain(title.substr(0, comma + 1)) + "\n" + plain(title.substr(comma + 2));
  }
  if (const auto space = nearest_middle(" "); space != std::string::npos) {
    return plain(title.substr(0, space)) + "\n" + plain(title.substr(space + 1));
  }
  return plain(title);
}

void write_png(mglGraph& graph, const std::filesystem::path& path) {
  write_via_temporary(path, [&](const std::filesystem::path& temporary) {
    graph.WritePNG(temporary.c_str(), "", false);
  });
}

mglData to_data(const std::vector<double>& values) {
  mglData data(static_cast<long>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) data.a[i] = values[i];
  return data;
}

// Viridis at five stops, interpolated linearly: readable in grey and for the
// colour-blind, like matplotlib's default.
void fill_cell(mglGraph& graph, double x0, double y0, double x1, double y1,
               const std::string& colour) {
  graph.Face(mglPoint(x0, y0), mglPoint(x1, y0), mglPoint(x0, y1), mglPoint(x1, y1),
             colour.c_str());
}

/// The corner for a line plot's legend where the lines pass least: MathGL's
/// positions 0 (bottom left), 1 (bottom right), 2 (top left), 3 (top right).
/// Counted over the points (and the straight segments between them, sampled)
/// inside a box of 45 % of the width and 30 % of the height at each corner.
int emptiest_corner(const LinePlot& plot, double x_min, double x_max, double y_min, double y_max) {
  int hits[4] = {0, 0, 0, 0};
  auto count = [&](double x, double y) {
    const double u = (x - x_min) / (x_max - x_min), v = (y - y_min) / (y_max - y_min);
    if (!std::isfinite(u) || !std::isfinite(v)) return;
    const bool left = u <= 0.45, right = u >= 0.55, bottom = v <= 0.30, top = v >= 0.70;
    if (bottom && left) ++hits[0];
    if (bottom && right) ++hits[1];
    if (top && left) ++hits[2];
    if (top && right) ++hits[3];
  };
  for (const auto& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      count(s.x[i], s.y[i]);
      if (i + 1 == s.x.size()) continue;
      for (int k = 1; k < 4; ++k) {
        const double t = k / 4.0;
        count(s.x[i] + t * (s.x[i + 1] - s.x[i]), s.y[i] + t * (s.y[i + 1] - s.y[i]));
      }
    }
  }
  // Ties keep the conventional order: bottom right, top right, top left, bottom left.
  int best = 1;
  for (int corner : {3, 2, 0}) {
    if (hits[corner] < hits[best]) best = corner;
  }
  return best;
}

}  // namespace

namespace {

/// Draws `plot` into the current (sub)plot of `graph`: axes, grid, lines and
/// legend; the title only if `with_title`, the x label only if `with_x_label`.
void draw_line_plot(mglGraph& graph, const LinePlot& plot, bool with_title, bool with_x_label) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (const auto& s : plot.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("save_line_plot: series '" + s.label +
                                  "' has x and y of different sizes");
    }
    for (double v : s.x) x_min = std::min(x_min, v), x_max = std::max(x_max, v);
    for (double v : s.y) {
      if (std::isfinite(v) && (!plot.log_y || v > 0))
        y_min = std::min(y_min, v), y_max = std::max(y_max, v);
    }
  }
  if (!std::isfinite(x_min)) x_min = 0, x_max = 1, y_min = plot.log_y ? 1 : 0, y_max = y_min + 1;
  if (x_max <= x_min) x_max = x_min + 1;
  if (y_max <= y_min) y_max = plot.log_y ? y_min * 10 : y_min + 1;
  double y_low, y_high;
  if (plot.log_y) {
    // 5 % of the decades on either side.
    const double decades = std::log10(y_max / y_min);
    y_low = y_min / std::pow(10.0, 0.05 * decades);
    y_high = y_max * std::pow(10.0, 0.05 * decades);
  } else {
    const double pad = 0.05 * (y_max - y_min);
    y_low = y_min - pad, y_high = y_max + pad;
  }
  if (plot.pad_x) {
    const double x_pad = 0.05 * (x_max - x_min);
    x_min -= x_pad, x_max += x_pad;
  }
  if (with_title) graph.Title(fitted_title(plot.title).c_str(), "", 4.5);
  // Values in their own units: MathGL would write -1200 as -1.2 under a
  // "x10^3" tucked in a corner.
  graph.SetTuneTicks(0);
  // Whole numbers where the span allows, so that -1000 is not written 1e3.
  if (!plot.log_y && y_high - y_low >= 20) graph.SetTickTempl('y', "%.0f");
  graph.SetRanges(x_min, x_max, y_low, y_high);
  graph.SetFunc("", plot.log_y ? "lg(y)" : "");
  graph.SetOrigin(x_min, y_low);
  graph.Axis();
  graph.Grid("xy", "h:");
  graph.Box();
  if (with_x_label) graph.Label('x', plain(plot.x_label).c_str(), 0);
  // Shifted left, clear of tick labels as wide as "-0.06", which it crossed.
  graph.Label('y', plain(plot.y_label).c_str(), 0,
              y_high - y_low >= 20 ? "value 0.2" : "value 0.12");
  bool any_entry = false;
  for (const auto& s : plot.series) {
    if (s.x.empty()) continue;
    graph.Plot(to_data(s.x), to_data(s.y), s.style.c_str());
    if (s.label.empty()) continue;
    graph.AddLegend(plain(s.label).c_str(), s.style.c_str());
    any_entry = true;
  }
  if (any_entry) {
    // The emptiest corner, judged where the lines are drawn (log scale included).
    LinePlot drawn = plot;
    if (plot.log_y) {
      for (auto& s : drawn.series) {
        for (double& v : s.y) v = v > 0 ? std::log10(v) : std::nan("");
      }
    }
    const double low = plot.log_y ? std::log10(y_low) : y_low;
    const double high = plot.log_y ? std::log10(y_high) : y_high;
    graph.Legend(emptiest_corner(drawn, x_min, x_max, low, high), "#");
  }
  graph.ClearLegend();
  graph.SetFunc("", "");
  graph.SetTickTempl('y', "");
}

/// Large x values (env steps) in thousands or millions, said in the label:
/// otherwise MathGL factors them out into a "x10^5" in a corner.
LinePlot with_readable_x(const LinePlot& plot) {
  double largest = 0;
  for (const auto& s : plot.series) {
    for (double v : s.x) {
      if (std::isfinite(v)) largest = std::max(largest, std::abs(v));
    }
  }
  const auto [scale, unit] = largest >= 1e6   ? std::pair{1e6, "millions"}
                             : largest >= 1e4 ? std::pair{1e3, "thousands"}
                                              : std::pair{1.0, ""};
  if (scale == 1.0) return plot;
  LinePlot scaled = plot;
  for (auto& s : scaled.series) {
    for (double& v : s.x) v /= scale;
  }
  scaled.x_label += fmt::format(" ({})", unit);
  return scaled;
}

}  // namespace

void save_line_plot(const std::filesystem::path& path, const LinePlot& plot) {
  mglGraph graph(0, 900, 560);
  graph.SetFontSize(3);
  draw_line_plot(graph, with_readable_x(plot), true, true);
  write_png(graph, path);
}

void save_stacked_plot(const std::filesystem::path& path, const StackedPlot& plot) {
  if (plot.panels.empty() || plot.heights.size() != plot.panels.size()) {
    throw std::invalid_argument("save_stacked_plot: one height per panel, and at least one panel");
  }
  for (double h : plot.heights) {
    if (!(h > 0)) throw std::invalid_argument("save_stacked_plot: a height is not positive");
  }
  // Panels in rows of a grid, panel i taking heights[i] rows (in quarters of
  // the smallest), so that MathGL lays out the margins and the fonts itself;
  // a spare row under the last panel holds its x label.
  std::vector<int> rows;
  const double smallest = *std::min_element(plot.heights.begin(), plot.heights.end());
  int total_rows = 1;
  for (double h : plot.heights) {
    rows.push_back(std::max(4, static_cast<int>(std::lround(4 * h / smallest))));
    total_rows += rows.back();
  }
  mglGraph graph(0, 900, 300 + 45 * total_rows);
  graph.SetFontSize(3);
  // Years read as years ("2000", not "2e3" or a "x10^3" factor).
  graph.SetTuneTicks(0);
  graph.SetTickTempl('x', "%.0f");
  int row = 0;
  for (std::size_t i = 0; i < plot.panels.size(); ++i) {
    const bool last = i + 1 == plot.panels.size();
    graph.MultiPlot(1, total_rows, row, 1, rows[i], i == 0 ? "<>^" : last ? "<>_" : "<>");
    // MathGL scales fonts with the panel's size: undo it, so every panel's
    // text is the size of a single plot's.
    // (A single panel is a picture of the usual height, with the usual size.)
    const double base = plot.panels.size() == 1 ? 3.0 : 2.2;
    graph.SetFontSize(base * std::pow(static_cast<double>(total_rows - 1) / rows[i], 0.6));
    if (i == 0) graph.Title(fitted_title(plot.title).c_str(), "", 4.5);
    draw_line_plot(graph, plot.panels[i], false, last);
    row += rows[i];
  }
  write_png(graph, path);
}

void save_bar_chart(const std::filesystem::path& path, const BarChart& chart) {
  if (chart.labels.size() != chart.values.size() || chart.labels.empty()) {
    throw std::invalid_argument("save_bar_chart: one value per label, and at least one");
  }
  const int n = static_cast<int>(chart.values.size());
  double high = 0;
  std::size_t widest = 0;
  for (std::size_t i = 0; i < chart.values.size(); ++i) {
    if (!(chart.values[i] >= 0)) throw std::invalid_argument("save_bar_chart: a negative value");
    high = std::max(high, chart.values[i]);
    widest = std::max(widest, chart.labels[i].size());
  }
  if (high <= 0) high = 1;
  mglGraph graph(0, 900, 180 + 56 * n);
  graph.SetFontSize(3);
  graph.Title(fitted_title(chart.title).c_str(), "", 4.5);
  // The labels go left of the bars, written horizontally (MathGL would turn
  // y tick labels on their side): room for the longest, at about 1.1 % of
  // the width a character.
  const double left = std::min(0.55, 0.04 + 0.011 * static_cast<double>(widest));
  graph.InPlot(left, 0.97, 0.0, 1.0, true);
  graph.SetRanges(0, high * 1.15, -0.5, n - 0.5);
  graph.SetOrigin(0, -0.5);
  graph.SetTicks('y', 1e9);  // no y ticks: the labels name the bars
  graph.Axis("x");
  graph.Grid("x", "h:");
  graph.Box();
  mglData positions(n), values(n);
  for (int i = 0; i < n; ++i) {
    positions.a[i] = n - 1 - i;  // the first bar on top
    values.a[i] = chart.values[static_cast<std::size_t>(i)];
  }
  graph.Barh(positions, values, "b");
  graph.SetCut(false);
  for (int i = 0; i < n; ++i) {
    graph.Puts(mglPoint(-0.02 * high, positions.a[i]),
               plain(chart.labels[static_cast<std::size_t>(i)]).c_str(), "k:R", 3);
    graph.Puts(mglPoint(values.a[i] + 0.01 * high, positions.a[i]),
               fmt::format("{:.3f}", values.a[i]).c_str(), "k:L", 3);
  }
  graph.Label('x', plain(chart.value_label).c_str(), 0);
  write_png(graph, path);
}

void save_grouped_bar_chart(const std::filesystem::path& path, const GroupedBarChart& chart) {
  const auto n_series = static_cast<long>(chart.series.size());
  const auto n_groups = static_cast<long>(chart.groups.size());
  if (n_series == 0 || n_groups == 0 || chart.values.rows() != n_series ||
      chart.values.cols() != n_groups) {
    throw std::invalid_argument(
        "save_grouped_bar_chart: values must have one row per series and one column per group");
  }
  static const char* kColours[] = {"b", "r", "G", "m", "c", "y", "k", "h", "q", "e"};
  double low = 0, high = 0;
  for (long s = 0; s < n_series; ++s) {
    for (long g = 0; g < n_groups; ++g) {
      const double v = chart.values(s, g);
      if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
    }
  }
  if (high - low < 1e-12) high = low + 1;
  const double pad = 0.08 * (high - low);
  mglGraph graph(0, 1000, 560);
  graph.SetFontSize(3);
  graph.Title(fitted_title(chart.title).c_str(), "", 4.5);
  // The legend goes right of the bars, outside them, so it never hides one.
  graph.InPlot(0.0, 0.76, 0.0, 1.0, true);
  const double bottom = low < 0 ? low - pad : 0;
  graph.SetRanges(-0.5, n_groups - 0.5, bottom, high + pad);
  mglData ticks(n_groups);
  std::string tick_labels;
  for (long g = 0; g < n_groups; ++g) {
    ticks.a[g] = g;
    tick_labels += (g ? "\\n" : "") + plain(chart.groups[static_cast<std::size_t>(g)]);
  }
  graph.SetTicksVal('x', ticks, tick_labels.c_str());
  graph.SetBarWidth(0.8);
  // MathGL draws no bars for one x: a single group gets a second, empty one
  // outside the range.
  const long slots = std::max(n_groups, 2L);
  mglData x(slots), y(slots, n_series);
  std::string pens;
  for (long g = 0; g < slots; ++g) x.a[g] = g;
  for (long s = 0; s < n_series; ++s) {
    const char* colour = kColours[s % 10];
    pens += colour;
    for (long g = 0; g < slots; ++g) {
      const double v = g < n_groups ? chart.values(s, g) : 0.0;
      y.a[g + slots * s] = std::isfinite(v) ? v : 0.0;
    }
    graph.AddLegend(plain(chart.series[static_cast<std::size_t>(s)]).c_str(),
                    (std::string(colour) + "s").c_str());
  }
  // Bars rise and fall from zero; the axes with their labels sit at the
  // bottom, clear of bars that fall.
  graph.SetOrigin(-0.5, 0);
  graph.Bars(x, y, pens.c_str());
  graph.Line(mglPoint(-0.5, 0), mglPoint(n_groups - 0.5, 0), "k");
  graph.SetOrigin(-0.5, bottom);
  graph.Axis();
  graph.Grid("y", "h:");
  graph.Box();
  graph.Label('y', plain(chart.y_label).c_str(), 0, "value 0.12");
  graph.SetCut(false);
  graph.Legend(1.38, 1.0, "#");
  write_png(graph, path);
}

void save_grid_policy(const std::filesystem::path& path, const std::string& title,
                      const std::vector<std::string>& tiles, const std::vector<int>& arrows) {
  if (tiles.empty() || tiles.front().empty())
    throw std::invalid_argument("save_grid_policy: empty map");
  const int rows = static_cast<int>(tiles.size());
  const int cols = static_cast<int>(tiles.front().size());
  if (static_cast<int>(arrows.size()) != rows * cols) {
    throw std::invalid_argument("save_grid_policy: one arrow entry per cell is needed");
  }
  const int cell = std::clamp(560 / std::max(rows, cols), 40, 120);
  mglGraph graph(0, cols * cell + 80, rows * cell + 120);
  graph.SetFontSize(3);
  graph.Title(fitted_title(title).c_str(), "", 4);
  graph.SetRanges(0, cols, 0, rows);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const char letter = tiles[r][c];
      const std::string colour = letter == 'H'   ? "{x1F3A5F}"
                                 : letter == 'G' ? "{x2E9E4F}"
                                 : letter == 'S' ? "{xF2C14E}"
                                 : letter == 'F' ? "{xDCEBF7}"
                                 : letter == 'W' ? "{x404040}"
                                                 : "{xA0A0A0}";
      const double y0 = rows - r - 1;
      fill_cell(graph, c, y0, c + 1, y0 + 1, colour);
      graph.Line(mglPoint(c, y0), mglPoint(c + 1, y0), "k");
      graph.Line(mglPoint(c, y0), mglPoint(c, y0 + 1), "k");
      const int direction = arrows[static_cast<std::size_t>(r * cols + c)];
      const double cx = c + 0.5, cy = y0 + 0.5, half = 0.3;
      if (direction >= 0 && direction <= 3) {
        const double dx[] = {-half, 0, half, 0};
        const double dy[] = {0, -half, 0, half};
        graph.Line(mglPoint(cx - dx[direction], cy - dy[direction]),
                   mglPoint(cx + dx[direction], cy + dy[direction]), "r3_A");
      }
      if (letter != 'F') {
        graph.Puts(mglPoint(c + 0.12, y0 + 0.82), std::string(1, letter).c_str(),
                   letter == 'H' ? "w:L" : "k:L", 3);
      }
    }
  }
  graph.Box("k", false);
  write_png(graph, path);
}

void save_action_map(const std::filesystem::path& path, const ActionMap& map) {
  const auto rows = map.actions.rows(), cols = map.actions.cols();
  if (rows == 0 || cols == 0) throw std::invalid_argument("save_action_map: empty grid");
  if (!(map.x_max > map.x_min) || !(map.y_max > map.y_min)) {
    throw std::invalid_argument("save_action_map: empty range");
  }
  if (map.path_x.size() != map.path_y.size()) {
    throw std::invalid_argument("save_action_map: path x and y of different sizes");
  }
  // Distinct for the colour-blind (Okabe-Ito): blue, grey, orange, then more.
  static const char* kColours[] = {"{x0072B2}", "{xBBBBBB}", "{xE69F00}",
                                   "{x009E73}", "{xCC79A7}", "{x56B4E9}"};
  constexpr int kNumColours = sizeof(kColours) / sizeof(kColours[0]);
  mglGraph graph(0, 900, 620);
  graph.SetFontSize(3);
  graph.Title(fitted_title(map.title).c_str(), "", 4.5);
  graph.SetRanges(map.x_min, map.x_max, map.y_min, map.y_max);
  graph.SetOrigin(map.x_min, map.y_min);
  const double dx = (map.x_max - map.x_min) / cols, dy = (map.y_max - map.y_min) / rows;
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) {
      const int action = map.actions(r, c);
      if (action < 0) continue;
      const double x0 = map.x_min + c * dx, y0 = map.y_min + r * dy;
      fill_cell(graph, x0, y0, x0 + dx, y0 + dy, kColours[action % kNumColours]);
    }
  }
  graph.Axis();
  graph.Box();
  graph.Label('x', plain(map.x_label).c_str(), 0);
  graph.Label('y', plain(map.y_label).c_str(), 0, "value 0.12");
  for (std::size_t a = 0; a < map.action_names.size(); ++a) {
    graph.AddLegend(plain(map.action_names[a]).c_str(),
                    fmt::format("{}s", kColours[a % kNumColours]).c_str());
  }
  if (!map.path_x.empty()) {
    graph.Plot(to_data(map.path_x), to_data(map.path_y), "k2");
    graph.AddLegend("trajectory", "k2");
  }
  graph.Legend(1, "#");
  write_png(graph, path);
}

void draw_with_one_thread() {
  omp_set_num_threads(1);  // MathGL's parallel regions then run on the calling thread
  mgl_set_num_thr(1);
}

}  // namespace rl
