#include "envs/classic_control/mountain_car_picture.hpp"

#include <cmath>

#include "envs/classic_control/mountain_car.hpp"

namespace rl {
namespace {
double hill(double x) { return 0.45 * std::sin(3 * x) + 0.55; }
}  // namespace

double mountain_car_scale() {
  return kMountainCarWidth / (mountain_car::kMaxPosition - mountain_car::kMinPosition);
}

void draw_mountain_car(FlippedPicture& picture, double position, double goal_position) {
  using mountain_car::kMaxPosition;
  using mountain_car::kMinPosition;
  constexpr double kCarWidth = 40, kCarHeight = 20, kClearance = 10;
  const double scale = mountain_car_scale();

  std::vector<Point> ground;
  for (int k = 0; k < 100; ++k) {
    const double x = kMinPosition + (kMaxPosition - kMinPosition) * k / 99.0;
    ground.emplace_back((x - kMinPosition) * scale, hill(x) * scale);
  }
  picture.polyline(ground, colors::kBlack);

  const double tilt = std::cos(3 * position);
  const Point car_at{(position - kMinPosition) * scale, kClearance + hill(position) * scale};
  const double l = -kCarWidth / 2, r = kCarWidth / 2;
  picture.polygon(rotated({{l, 0}, {l, kCarHeight}, {r, kCarHeight}, {r, 0}}, tilt, car_at),
                  colors::kBlack);
  for (const Point& wheel : rotated({{kCarWidth / 4, 0}, {-kCarWidth / 4, 0}}, tilt, car_at)) {
    picture.circle(wheel.first, wheel.second, std::floor(kCarHeight / 2.5), {128, 128, 128});
  }

  const double flag_x = std::floor((goal_position - kMinPosition) * scale);
  const double flag_bottom = std::floor(hill(goal_position) * scale), flag_top = flag_bottom + 50;
  picture.line(flag_x, flag_bottom, flag_x, flag_top, colors::kBlack);
  picture.polygon({{flag_x, flag_top}, {flag_x, flag_top - 10}, {flag_x + 25, flag_top - 5}},
                  {204, 204, 0});
}

}  // namespace rl
