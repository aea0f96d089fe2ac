// FrozenLake-v1's frame in Gymnasium 1.0's layout (frozen_lake.py,
// _render_gui): square tiles of 64 pixels, smaller when the map is wider or
// taller than 8 (the frame is at most 512 pixels a side), each outlined in
// (180, 200, 230). Gymnasium paints picture tiles (ice, hole, goal, stool,
// elf); here: pale ice, a dark hole, a gold present at the goal, a wooden
// stool at the start, and the player as a green disc, with a red crack when
// it has fallen into a hole.
#include <algorithm>

#include "envs/toy_text/frozen_lake.hpp"
#include "rl/render/canvas.hpp"

namespace rl {

RgbFrame FrozenLake::render() const {
  constexpr Color kIce{214, 234, 248}, kHole{30, 60, 110}, kEdge{180, 200, 230};
  constexpr Color kGold{230, 180, 30}, kRibbon{200, 40, 40}, kWood{140, 90, 45};
  constexpr Color kPlayer{40, 150, 60}, kCrack{220, 30, 30};
  // Gymnasium's window is min(64 n, 512) a side and its tiles that // n, so
  // a map wider than 8 leaves a white strip at the right and bottom.
  const int width = std::min(64 * cols(), 512), height = std::min(64 * rows(), 512);
  const int cell_width = width / cols(), cell_height = height / rows();
  Canvas canvas(width, height, colors::kWhite);
  const double w = cell_width, h = cell_height;
  for (int row = 0; row < rows(); ++row) {
    for (int col = 0; col < cols(); ++col) {
      const double x = col * w, y = row * h;
      canvas.fill_rect(x, y, w, h, kIce);
      canvas.stroke_rect(x + 0.5, y + 0.5, w - 1, h - 1, kEdge);
      switch (params_.desc[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)]) {
        case 'H':
          canvas.fill_circle(x + w / 2, y + h / 2, 0.4 * std::min(w, h), kHole);
          break;
        case 'G':
          canvas.fill_rect(x + 0.25 * w, y + 0.3 * h, 0.5 * w, 0.5 * h, kGold);
          canvas.fill_rect(x + 0.46 * w, y + 0.3 * h, 0.08 * w, 0.5 * h, kRibbon);
          canvas.fill_rect(x + 0.2 * w, y + 0.22 * h, 0.6 * w, 0.1 * h, kRibbon);
          break;
        case 'S':
          canvas.fill_rect(x + 0.3 * w, y + 0.55 * h, 0.4 * w, 0.08 * h, kWood);
          canvas.fill_rect(x + 0.33 * w, y + 0.63 * h, 0.06 * w, 0.2 * h, kWood);
          canvas.fill_rect(x + 0.61 * w, y + 0.63 * h, 0.06 * w, 0.2 * h, kWood);
          break;
        default:
          break;
      }
    }
  }
  const double px = (position_ % cols()) * w + w / 2, py = (position_ / cols()) * h + h / 2;
  canvas.fill_circle(px, py, 0.28 * std::min(w, h), kPlayer);
  canvas.stroke_circle(px, py, 0.28 * std::min(w, h), colors::kWhite, 2);
  if (tile(position_) == 'H') {
    const double r = 0.3 * std::min(w, h);
    canvas.line(px - r, py - r, px + r, py + r, kCrack, 3);
    canvas.line(px - r, py + r, px + r, py - r, kCrack, 3);
  }
  return canvas.frame();
}

}  // namespace rl
