#pragma once
// A picture as Gymnasium's render_mode="rgb_array" returns one: `height` rows
// of `width` pixels, three bytes each (red, green, blue), row-major, the
// first row at the top.

#include <cstdint>
#include <vector>

namespace rl {

struct RgbFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< height * width * 3

  /// The three bytes of pixel (x, y), x to the right and y down from the
  /// top-left corner.
  const std::uint8_t* at(int x, int y) const {
    return pixels.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x)) *
                               3;
  }
};

/// `frame` made `factor` times smaller each way, each pixel the mean of the
/// factor x factor block it replaces (a partial block at the right or bottom
/// edge is dropped). Throws std::invalid_argument for a factor below 1 or
/// larger than the frame.
RgbFrame shrunk(const RgbFrame& frame, int factor);

}  // namespace rl
