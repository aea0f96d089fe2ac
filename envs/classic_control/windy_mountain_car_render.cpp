// The windy car's frame: MountainCar's (envs/classic_control/mountain_car_picture.hpp)
// and the last step's wind as a steel-blue arrow at the top, pointing where
// it blew, 60 pixels long per standard deviation of the wind (at most 250).
#include <algorithm>
#include <cmath>

#include "envs/classic_control/mountain_car_picture.hpp"
#include "envs/classic_control/windy_mountain_car.hpp"

namespace rl {

RgbFrame WindyMountainCar::render() const {
  constexpr Color kWindColor{70, 130, 180};
  constexpr double kPixelsPerDeviation = 60, kLongest = 250, kHeight = kMountainCarHeight - 30;
  FlippedPicture picture(kMountainCarWidth, kMountainCarHeight);
  draw_mountain_car(picture, car_.position, kGoalPosition);
  if (params_.wind_strength > 0 && wind_ != 0) {
    const double length =
        std::min(kLongest, kPixelsPerDeviation * std::abs(wind_) / params_.wind_strength);
    const double direction = wind_ > 0 ? 1 : -1;
    const double tail = kMountainCarWidth / 2.0 - direction * length / 2;
    const double head = kMountainCarWidth / 2.0 + direction * length / 2;
    picture.line(tail, kHeight, head - direction * 8, kHeight, kWindColor, 4);
    picture.polygon({{head, kHeight},
                     {head - direction * 14, kHeight + 8},
                     {head - direction * 14, kHeight - 8}},
                    kWindColor);
  }
  return picture.frame();
}

}  // namespace rl
