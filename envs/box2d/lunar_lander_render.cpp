// LunarLander-v3's frame as Gymnasium 1.2 draws it (lunar_lander.py, render):
// 600 x 400 pixels at 30 per metre, y up; the sky above the moon's surface
// black and the ground white; the hull and legs (128, 102, 230) outlined in
// (77, 77, 128); at each end of the pad a white pole 50 pixels high with a
// yellow (204, 204, 0) flag. Gymnasium's engine flames are particles that fly
// off and fade; here each engine that fired in the last step leaves a short
// trail of dots in its exhaust direction, coloured as Gymnasium colours a
// particle of that age.
#include <algorithm>
#include <cmath>

#include "envs/box2d/lunar_lander.hpp"
#include "envs/classic_control/flipped_picture.hpp"

namespace rl {

RgbFrame LunarLanderWorld::render() const {
  constexpr int kWidth = 600, kHeight = 400, kChunks = 11;
  constexpr double kScale = 30, kWorldW = kWidth / kScale, kWorldH = kHeight / kScale;
  constexpr Color kBody{128, 102, 230}, kOutline{77, 77, 128}, kFlag{204, 204, 0};
  FlippedPicture picture(kWidth, kHeight);
  if (terrain_.size() == kChunks) {
    for (int i = 0; i + 1 < kChunks; ++i) {
      const double x0 = kWorldW / (kChunks - 1) * i, x1 = kWorldW / (kChunks - 1) * (i + 1);
      const auto k = static_cast<std::size_t>(i);
      picture.polygon({{x0 * kScale, terrain_[k] * kScale},
                       {x1 * kScale, terrain_[k + 1] * kScale},
                       {x1 * kScale, kHeight},
                       {x0 * kScale, kHeight}},
                      colors::kBlack);
    }
  }
  for (const Flame& flame : flames_) {
    const double length = std::hypot(flame.dx, flame.dy);
    if (length == 0) continue;
    // Dots 0.2 m apart: what a particle of each age would have flown.
    for (int k = 0; k < 6; ++k) {
      // A particle's colour at time-to-live ttl: Gymnasium's formula.
      const double ttl = flame.power - 0.15 * k;
      const auto channel = [](double v) {
        return static_cast<std::uint8_t>(std::clamp(v, 0.2, 1.0) * 255);
      };
      const Color color{channel(0.15 + ttl), channel(0.5 * ttl), channel(0.5 * ttl)};
      const double step = (0.15 + 0.2 * k) / length;
      picture.circle((flame.x + flame.dx * step) * kScale, (flame.y + flame.dy * step) * kScale,
                     2 + 0.6 * k, color);
    }
  }
  for (const auto& part : lander_parts()) {
    std::vector<Point> corners;
    for (const auto& corner : part) corners.emplace_back(corner[0] * kScale, corner[1] * kScale);
    picture.polygon(corners, kBody);
    corners.push_back(corners.front());
    picture.polyline(corners, kOutline);
  }
  for (const double pad_x : {kWorldW / (kChunks - 1) * 4, kWorldW / (kChunks - 1) * 6}) {
    const double x = pad_x * kScale, bottom = kWorldH / 4 * kScale, top = bottom + 50;
    picture.line(x, bottom, x, top, colors::kWhite);
    picture.polygon({{x, top}, {x, top - 10}, {x + 25, top - 5}}, kFlag);
  }
  return picture.frame();
}

}  // namespace rl
