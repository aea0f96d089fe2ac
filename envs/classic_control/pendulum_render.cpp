// Pendulum-v1's frame as Gymnasium 1.0 draws it (pendulum.py, render): 500 x
// 500 pixels showing 2.2 units each way from the pivot; the rod (204, 77, 77),
// 1 unit long and 0.2 wide, with round ends, at theta from upright; a black
// pivot of radius 0.05. (Gymnasium also scales an arrow image by the last
// torque; this frame leaves it out.)
#include <cmath>

#include "envs/classic_control/flipped_picture.hpp"
#include "envs/classic_control/pendulum.hpp"

namespace rl {

RgbFrame Pendulum::render() const {
  constexpr int kSide = 500;
  constexpr double kScale = kSide / (2.2 * 2), kOffset = kSide / 2;
  constexpr double kRodLength = 1 * kScale, kRodWidth = 0.2 * kScale;
  constexpr Color kRodColor{204, 77, 77};
  FlippedPicture picture(kSide, kSide);
  const double angle = theta_ + M_PI / 2;
  picture.polygon(rotated({{0, -kRodWidth / 2},
                           {0, kRodWidth / 2},
                           {kRodLength, kRodWidth / 2},
                           {kRodLength, -kRodWidth / 2}},
                          angle, {kOffset, kOffset}),
                  kRodColor);
  picture.circle(kOffset, kOffset, std::floor(kRodWidth / 2), kRodColor);
  const Point end = rotated({{kRodLength, 0}}, angle, {kOffset, kOffset}).front();
  picture.circle(end.first, end.second, std::floor(kRodWidth / 2), kRodColor);
  picture.circle(kOffset, kOffset, std::floor(0.05 * kScale), colors::kBlack);
  return picture.frame();
}

}  // namespace rl
