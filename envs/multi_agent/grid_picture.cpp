#include "envs/multi_agent/grid_picture.hpp"

#include <cmath>
#include <map>
#include <string>

namespace rl {
namespace {
constexpr Color kAppleRed{214, 39, 40}, kAppleDark{150, 20, 20};
constexpr Color kLeafGreen{44, 160, 44}, kStemBrown{110, 70, 30};
constexpr Color kFlagPole{90, 90, 90};
}  // namespace

Color agent_color(int agent) {
  static constexpr Color kPalette[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},
                                       {148, 103, 189}, {140, 86, 75},  {227, 119, 194},
                                       {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return kPalette[agent % 9];
}

GridPicture::GridPicture(int rows, int cols)
    : rows_(rows), cols_(cols), canvas_(1 + cols * kPitch, 1 + rows * kPitch, colors::kWhite) {}

void GridPicture::fill_cell(int row, int col, Color color) {
  canvas_.fill_rect(left(col), top(row), kCell, kCell, color);
}

void GridPicture::apple(int row, int col) {
  const double cx = left(col) + kCell / 2.0, cy = top(row) + kCell / 2.0 + 3;
  canvas_.line(cx, cy - 14, cx + 3, cy - 21, kStemBrown, 2.5);
  canvas_.polygon({{cx + 2, cy - 16}, {cx + 11, cy - 22}, {cx + 15, cy - 18}, {cx + 6, cy - 13}},
                  kLeafGreen, kLeafGreen, 0);
  canvas_.fill_circle(cx, cy, 16, kAppleRed);
  canvas_.stroke_circle(cx, cy, 16, kAppleDark, 1.5);
}

void GridPicture::agents(const std::vector<std::pair<int, int>>& cells) {
  std::map<std::pair<int, int>, int> sharing, drawn;
  for (const auto& cell : cells) ++sharing[cell];
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const auto& [row, col] = cells[k];
    const int share = sharing[cells[k]], slot = drawn[cells[k]]++;
    const double radius = share == 1 ? 17 : 17.0 / share + 3;
    const double cx = left(col) + kCell * (slot + 0.5) / share, cy = top(row) + kCell / 2.0;
    const Color color = agent_color(static_cast<int>(k));
    canvas_.fill_circle(cx, cy, radius, color);
    canvas_.stroke_circle(cx, cy, radius, colors::kBlack, 1.5);
    canvas_.text(std::to_string(k), cx, cy, radius * 1.1, colors::kWhite, Weight::kBold);
  }
}

void GridPicture::badge(int row, int col, int level) {
  // lbforaging: a hexagon of radius grid_size / 5 at three quarters of the
  // cell's pitch across and down.
  const double cx = col * kPitch + 0.75 * kPitch, cy = row * kPitch + 0.75 * kPitch;
  const double radius = kCell / 5.0;
  std::vector<std::pair<double, double>> corners;
  for (int i = 0; i < 6; ++i) {
    const double angle = 2 * M_PI * i / 6;
    corners.emplace_back(cx + radius * std::cos(angle), cy + radius * std::sin(angle));
  }
  canvas_.polygon(corners, colors::kWhite, colors::kBlack, 1);
  canvas_.text(std::to_string(level), cx, cy, 13, colors::kBlack, Weight::kBold);
}

void GridPicture::flag(int row, int col) {
  const double x = left(col) + 14, bottom = top(row) + kCell - 7;
  canvas_.line(x, bottom, x, top(row) + 6, kFlagPole, 3);
  canvas_.polygon({{x + 1.5, top(row) + 6}, {x + 25, top(row) + 13}, {x + 1.5, top(row) + 20}},
                  kLeafGreen, kLeafGreen, 0);
}

void GridPicture::draw_lines() {
  for (int r = 0; r <= rows_; ++r) {
    canvas_.line(0, r * kPitch + 0.5, cols_ * kPitch + 1, r * kPitch + 0.5, colors::kBlack);
  }
  for (int c = 0; c <= cols_; ++c) {
    canvas_.line(c * kPitch + 0.5, 0, c * kPitch + 0.5, rows_ * kPitch + 1, colors::kBlack);
  }
}

RgbFrame GridPicture::frame() {
  draw_lines();
  return canvas_.frame();
}

}  // namespace rl
