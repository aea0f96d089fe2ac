#include "rl/render/episode_film.hpp"

#include <algorithm>
#include <stdexcept>

#include "rl/render/canvas.hpp"
#include "rl/render/frame_sheet.hpp"

namespace rl {

void EpisodeFilm::add(RgbFrame frame, std::string caption) {
  frames_.push_back(std::move(frame));
  captions_.push_back(std::move(caption));
}

void EpisodeFilm::write_sheet(const std::filesystem::path& path, const std::string& title) const {
  if (frames_.empty()) throw std::invalid_argument("no frames to write to " + path.string());
  // Small enough that a 50-step episode fits one screenful of rows, large
  // enough that a cell's digits stay readable.
  constexpr double kTileWidth = 256;
  const double scale = std::min(1.0, kTileWidth / frames_.front().width);
  write_png(path, frame_sheet(title, frames_, captions_, {8, scale}));
}

}  // namespace rl
