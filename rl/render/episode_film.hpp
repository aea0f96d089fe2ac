#pragma once
// The frames of one episode, each with its caption, kept to be written as a
// sheet (rl/render/frame_sheet.hpp): "watch the agent" where no video plays.
//
//   EpisodeFilm film;
//   film.add(env.render(), "start");
//   ... film.add(env.render(), "step 1: +0.25") after each step ...
//   film.write_sheet(run_dir / "episode.png", "CoopGoal-v0, team reward");

#include <filesystem>
#include <string>
#include <vector>

#include "rl/render/rgb_frame.hpp"

namespace rl {

class EpisodeFilm {
 public:
  void add(RgbFrame frame, std::string caption);
  std::size_t size() const { return frames_.size(); }
  bool empty() const { return frames_.empty(); }
  const std::vector<RgbFrame>& frames() const { return frames_; }

  /// All frames, eight to a row, each shown about 256 pixels wide (never
  /// enlarged), under `title`; written atomically. Throws
  /// std::invalid_argument when the film is empty.
  void write_sheet(const std::filesystem::path& path, const std::string& title) const;

 private:
  std::vector<RgbFrame> frames_;
  std::vector<std::string> captions_;
};

}  // namespace rl
