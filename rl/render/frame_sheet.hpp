#pragma once
// An episode on one picture: its frames side by side, a caption under each
// (the step, what was done, what it paid), a title on top. A sheet shows every
// step at once where a video cannot be shown (a summary, a report, a README).

#include <string>
#include <vector>

#include "rl/render/rgb_frame.hpp"

namespace rl {

struct SheetLayout {
  int columns = 8;     ///< frames to a row
  double scale = 0.5;  ///< each frame's size on the sheet
};

/// Throws std::invalid_argument when there are no frames, frames of
/// different sizes, or a caption count that is not the frame count.
RgbFrame frame_sheet(const std::string& title, const std::vector<RgbFrame>& frames,
                     const std::vector<std::string>& captions, SheetLayout layout = {});

}  // namespace rl
