#pragma once
// Gymnasium draws its classic-control frames on a pygame surface in y-up
// coordinates (the origin at the bottom left) and flips the surface before
// returning it; a FlippedPicture takes the same coordinates, so each env's
// render() reads like Gymnasium's description of its frame.

#include <utility>
#include <vector>

#include "rl/render/canvas.hpp"

namespace rl {

using Point = std::pair<double, double>;

/// `points` turned by `angle` radians counter-clockwise about the origin (as
/// pygame's Vector2.rotate_rad), then moved by `offset`.
std::vector<Point> rotated(std::vector<Point> points, double angle, Point offset = {0, 0});

class FlippedPicture {
 public:
  FlippedPicture(int width, int height);

  void polygon(const std::vector<Point>& points, Color color);
  void circle(double cx, double cy, double radius, Color color);
  void line(double x0, double y0, double x1, double y1, Color color, double width = 1);
  /// An open polyline.
  void polyline(const std::vector<Point>& points, Color color, double width = 1);

  RgbFrame frame() const { return canvas_.frame(); }

 private:
  double up(double y) const { return height_ - y; }

  double height_;
  Canvas canvas_;
};

}  // namespace rl
