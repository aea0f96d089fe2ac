#include "envs/classic_control/flipped_picture.hpp"

#include <cmath>

namespace rl {

std::vector<Point> rotated(std::vector<Point> points, double angle, Point offset) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto& [x, y] : points) {
    const double turned_x = x * c - y * s, turned_y = x * s + y * c;
    x = turned_x + offset.first, y = turned_y + offset.second;
  }
  return points;
}

FlippedPicture::FlippedPicture(int width, int height)
    : height_(height), canvas_(width, height, colors::kWhite) {}

void FlippedPicture::polygon(const std::vector<Point>& points, Color color) {
  std::vector<Point> flipped = points;
  for (auto& point : flipped) point.second = up(point.second);
  canvas_.polygon(flipped, color, color, 0);
}

void FlippedPicture::circle(double cx, double cy, double radius, Color color) {
  canvas_.fill_circle(cx, up(cy), radius, color);
}

void FlippedPicture::line(double x0, double y0, double x1, double y1, Color color, double width) {
  // pygame's hline and vline fill whole pixels: pixel row y of the surface is
  // row height - 1 - y once flipped, centred half a pixel further.
  if (y0 == y1 && width == 1) {
    canvas_.line(x0, up(y0) - 0.5, x1, up(y1) - 0.5, color, width);
  } else if (x0 == x1 && width == 1) {
    canvas_.line(x0 + 0.5, up(y0), x1 + 0.5, up(y1), color, width);
  } else {
    canvas_.line(x0, up(y0), x1, up(y1), color, width);
  }
}

void FlippedPicture::polyline(const std::vector<Point>& points, Color color, double width) {
  for (std::size_t k = 1; k < points.size(); ++k) {
    line(points[k - 1].first, points[k - 1].second, points[k].first, points[k].second, color,
         width);
  }
}

}  // namespace rl
