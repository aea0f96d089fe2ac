// Acrobot-v1's frame as Gymnasium 1.0 draws it (acrobot.py, render): 500 x
// 500 pixels showing 2.2 units each way from the pivot; a black line one link
// length above the pivot (the height the tip must pass); each link (0, 204,
// 204), 1 unit long and 0.2 wide, hanging from a joint (204, 204, 0) of
// radius 0.1.
#include <cmath>

#include "envs/classic_control/acrobot.hpp"
#include "envs/classic_control/flipped_picture.hpp"

namespace rl {

RgbFrame Acrobot::render() const {
  constexpr int kSide = 500;
  constexpr double kLink = 1.0, kBound = 2 * kLink + 0.2;
  constexpr double kScale = kSide / (kBound * 2), kOffset = kSide / 2.0;
  FlippedPicture picture(kSide, kSide);
  const double theta1 = state_[0], theta2 = state_[1];
  // Gymnasium's joint positions, with its [:, ::-1] swap of the two axes.
  const Point elbow{kLink * std::sin(theta1) * kScale, -kLink * std::cos(theta1) * kScale};
  const Point joints[] = {{0, 0}, elbow};
  const double angles[] = {theta1 - M_PI / 2, theta1 + theta2 - M_PI / 2};
  picture.line(-2.2 * kScale + kOffset, 1 * kScale + kOffset, 2.2 * kScale + kOffset,
               1 * kScale + kOffset, colors::kBlack);
  for (int k = 0; k < 2; ++k) {
    const double x = joints[k].first + kOffset, y = joints[k].second + kOffset;
    const double length = kLink * kScale, half = 0.1 * kScale;
    picture.polygon(
        rotated({{0, -half}, {0, half}, {length, half}, {length, -half}}, angles[k], {x, y}),
        {0, 204, 204});
    picture.circle(x, y, std::floor(0.1 * kScale), {204, 204, 0});
  }
  return picture.frame();
}

}  // namespace rl
