#include "rl/render/rgb_frame.hpp"

#include <stdexcept>
#include <string>

namespace rl {

RgbFrame shrunk(const RgbFrame& frame, int factor) {
  if (factor < 1 || factor > frame.width || factor > frame.height) {
    throw std::invalid_argument("cannot shrink a " + std::to_string(frame.width) + " x " +
                                std::to_string(frame.height) + " frame by " +
                                std::to_string(factor));
  }
  if (factor == 1) return frame;
  RgbFrame small;
  small.width = frame.width / factor;
  small.height = frame.height / factor;
  small.pixels.resize(static_cast<std::size_t>(small.width) * small.height * 3);
  const int area = factor * factor;
  std::uint8_t* out = small.pixels.data();
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* in = frame.at(x * factor, y * factor + dy);
        for (int dx = 0; dx < factor; ++dx) {
          for (int c = 0; c < 3; ++c) sum[c] += in[dx * 3 + c];
        }
      }
      // Rounded to nearest, so a flat colour stays exactly itself.
      for (int c = 0; c < 3; ++c) *out++ = static_cast<std::uint8_t>((sum[c] + area / 2) / area);
    }
  }
  return small;
}

}  // namespace rl
