#pragma once
// TensorBoard event files, written without TensorFlow: scalars as `Event`
// protocol-buffer records in the TFRecord framing (length, masked CRC-32C of the
// length, data, masked CRC-32C of the data), so `tensorboard --logdir DIR` plots
// them. Metric names follow the CleanRL convention: "charts/episodic_return",
// "losses/td_loss", "charts/SPS".

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rl {

class TensorBoardWriter {
 public:
  /// Events go to DIR/events.out.tfevents.<seconds>.rl.<pid>; the folder is created.
  explicit TensorBoardWriter(const std::filesystem::path& dir);

  void add_scalar(const std::string& tag, double value, std::int64_t step);
  /// Text under `tag` (TensorBoard's Text tab), such as a diagnostic's message.
  void add_text(const std::string& tag, const std::string& text, std::int64_t step);
  /// Writes every event so far; the file on disk is always whole (written atomically).
  void flush() const;

  const std::filesystem::path& path() const { return path_; }

 private:
  void append_event(const std::string& event);

  std::filesystem::path path_;
  std::string records_;
};

/// A scalar read back from an event file (for tests and tools).
struct ScalarEvent {
  std::string tag;
  double value;
  std::int64_t step;
};

/// Reads the scalars of an event file, checking every record's CRCs; throws
/// std::runtime_error naming the file on a damaged record.
std::vector<ScalarEvent> read_scalar_events(const std::filesystem::path& path);

}  // namespace rl
