#include "rl/render/frame_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rl/render/canvas.hpp"

namespace rl {
namespace {

constexpr double kMargin = 8, kGap = 6;
constexpr double kTitleSize = 16, kCaptionSize = 12;
constexpr double kTitleBand = 30, kCaptionBand = 18;
constexpr double kMinimumTextSize = 8;

/// The largest size up to `size` at which `text` fits in `width`.
double fitting_size(Canvas& canvas, const std::string& text, double size, double width,
                    Weight weight) {
  const double natural = canvas.text_width(text, size, weight);
  if (natural <= width) return size;
  return std::max(kMinimumTextSize, size * width / natural);
}

}  // namespace

RgbFrame frame_sheet(const std::string& title, const std::vector<RgbFrame>& frames,
                     const std::vector<std::string>& captions, SheetLayout layout) {
  if (frames.empty()) throw std::invalid_argument("frame_sheet: no frames");
  if (captions.size() != frames.size()) {
    throw std::invalid_argument("frame_sheet: " + std::to_string(captions.size()) +
                                " captions for " + std::to_string(frames.size()) + " frames");
  }
  if (layout.columns < 1 || !(layout.scale > 0)) {
    throw std::invalid_argument("frame_sheet: columns must be at least 1 and scale positive");
  }
  const int frame_width = frames.front().width, frame_height = frames.front().height;
  for (const RgbFrame& frame : frames) {
    if (frame.width != frame_width || frame.height != frame_height) {
      throw std::invalid_argument("frame_sheet: the frames differ in size");
    }
  }
  const int count = static_cast<int>(frames.size());
  const int columns = std::min(layout.columns, count);
  const int rows = (count + columns - 1) / columns;
  const double tile_width = std::round(frame_width * layout.scale);
  const double tile_height = std::round(frame_height * layout.scale);
  const double width = 2 * kMargin + columns * tile_width + (columns - 1) * kGap;
  const double height =
      kMargin + kTitleBand + rows * (tile_height + kCaptionBand) + (rows - 1) * kGap + kMargin;
  Canvas canvas(static_cast<int>(width), static_cast<int>(height), colors::kWhite);
  const double usable = width - 2 * kMargin;
  canvas.text(title, width / 2, kMargin + kTitleBand / 2,
              fitting_size(canvas, title, kTitleSize, usable, Weight::kBold), colors::kBlack,
              Weight::kBold);
  for (int k = 0; k < count; ++k) {
    const double x = kMargin + (k % columns) * (tile_width + kGap);
    const double y = kMargin + kTitleBand + (k / columns) * (tile_height + kCaptionBand + kGap);
    canvas.draw(frames[static_cast<std::size_t>(k)], x, y, tile_width / frame_width);
    const std::string& caption = captions[static_cast<std::size_t>(k)];
    canvas.text(caption, x + tile_width / 2, y + tile_height + kCaptionBand / 2,
                fitting_size(canvas, caption, kCaptionSize, tile_width, Weight::kNormal),
                colors::kBlack);
  }
  return canvas.frame();
}

}  // namespace rl
