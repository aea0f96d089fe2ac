#pragma once
// TensorBoard event files, written without TensorFlow: scalars as `Event`
// protocol-buffer records in the TFRecord framing (length, masked CRC-32C of the
// length, data, masked CRC-32C of the data), so `tensorboard --logdir DIR` plots
// them. Metric names follow the CleanRL convention: "charts/episodic_return",
// "losses/td_loss", "charts/SPS".
//
// The file is appended to, as TensorFlow's own writer does: events wait in
// memory until flush(), or until kPendingBytes of them are waiting, so a long
// run's memory stays flat however much it logs. An append that fails (a full
// disk) is cut back off, so the file always ends with a whole record; only a
// process killed in the middle of a write can leave a cut one at the end, which
// TensorBoard, and read_scalar_events, read as the end of the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rl {

class TensorBoardWriter {
 public:
  /// Events waiting in memory before they are appended without a flush().
  static constexpr std::size_t kPendingBytes = 64 * 1024;

  /// Events go to DIR/events.out.tfevents.<seconds>.rl.<pid>; the folder is created.
  explicit TensorBoardWriter(const std::filesystem::path& dir);
  /// Goes on with the event file `path`, cut back to its first `bytes` (what a
  /// checkpoint recorded as bytes_written()): the events logged after that
  /// checkpoint are dropped, since the resumed run logs them again. Throws
  /// std::runtime_error naming the file if it is missing or shorter.
  TensorBoardWriter(const std::filesystem::path& path, std::uint64_t bytes);
  /// Appends what is still in memory, if it can (a run that fails keeps its events).
  ~TensorBoardWriter();
  TensorBoardWriter(const TensorBoardWriter&) = delete;
  TensorBoardWriter& operator=(const TensorBoardWriter&) = delete;

  void add_scalar(const std::string& tag, double value, std::int64_t step);
  /// Text under `tag` (TensorBoard's Text tab), such as a diagnostic's message.
  void add_text(const std::string& tag, const std::string& text, std::int64_t step);
  /// Appends every event still in memory. Throws std::runtime_error naming the
  /// file if it cannot (the part appended is cut back off).
  void flush();

  const std::filesystem::path& path() const { return path_; }
  /// The file's length after the last flush: every event up to then, whole.
  std::uint64_t bytes_written() const { return written_; }

 private:
  void append_event(const std::string& event);

  std::filesystem::path path_;
  std::string pending_;        ///< records not yet in the file
  std::uint64_t written_ = 0;  ///< bytes in the file
};

/// A scalar read back from an event file (for tests and tools).
struct ScalarEvent {
  std::string tag;
  double value;
  std::int64_t step;
};

/// Reads the scalars of an event file, checking every record's CRCs; throws
/// std::runtime_error naming the file on a damaged record. A record cut short
/// at the very end (a write the process did not live to finish) ends the file.
std::vector<ScalarEvent> read_scalar_events(const std::filesystem::path& path);

}  // namespace rl
