#include "rl/tensorboard.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "rl/crc32c.hpp"
#include "rl/files.hpp"

namespace rl {
namespace {

// Protocol-buffer wire format, just what Event and Summary need.
void put_varint(std::string& out, std::uint64_t value) {
  while (value >= 0x80) {
    out += static_cast<char>((value & 0x7f) | 0x80);
    value >>= 7;
  }
  out += static_cast<char>(value);
}
void put_key(std::string& out, int field, int wire_type) {
  put_varint(out, (field << 3) | wire_type);
}
template <class T>
void put_fixed(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // little-endian, as x86 and ARM are
  out.append(bytes, sizeof(T));
}
void put_bytes(std::string& out, int field, const std::string& bytes) {
  put_key(out, field, 2);
  put_varint(out, bytes.size());
  out += bytes;
}

// Event: wall_time = 1 (double), step = 2 (int64), file_version = 3 (string),
// summary = 5 (Summary: repeated Value value = 1; Value: tag = 1, simple_value = 2).
std::string event(double wall_time, std::int64_t step) {
  std::string out;
  put_key(out, 1, 1);
  put_fixed(out, wall_time);
  put_key(out, 2, 0);
  put_varint(out, static_cast<std::uint64_t>(step));
  return out;
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::uint32_t masked(std::uint32_t crc) { return ((crc >> 15) | (crc << 17)) + 0xa282ead8u; }

// A cursor over protocol-buffer bytes, for reading events back.
struct Reader {
  std::string_view data;
  std::size_t at = 0;
  bool done() const { return at >= data.size(); }
  std::uint64_t varint() {
    std::uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (done()) throw std::runtime_error("truncated varint");
      const auto byte = static_cast<unsigned char>(data[at++]);
      value |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
      if (!(byte & 0x80)) return value;
    }
    throw std::runtime_error("bad varint");
  }
  std::string_view take(std::size_t n) {
    if (at + n > data.size()) throw std::runtime_error("truncated field");
    auto part = data.substr(at, n);
    at += n;
    return part;
  }
  void skip(int wire_type) {
    if (wire_type == 0)
      varint();
    else if (wire_type == 1)
      take(8);
    else if (wire_type == 2)
      take(varint());
    else if (wire_type == 5)
      take(4);
    else
      throw std::runtime_error("unknown wire type");
  }
};

template <class T>
T fixed(std::string_view bytes) {
  T value;
  std::memcpy(&value, bytes.data(), sizeof(T));
  return value;
}

}  // namespace

TensorBoardWriter::TensorBoardWriter(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  // The process id keeps two writers started in the same second apart.
  path_ = dir / fmt::format("events.out.tfevents.{}.rl.{}", static_cast<long long>(now_seconds()),
                            static_cast<long>(getpid()));
  std::filesystem::remove(path_);  // a file of the same second and process is not ours to extend
  std::string first = event(now_seconds(), 0);
  put_bytes(first, 3, "brain.Event:2");
  append_event(first);
}

TensorBoardWriter::TensorBoardWriter(const std::filesystem::path& path, std::uint64_t bytes)
    : path_(path), written_(bytes) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error || size < bytes) {
    throw std::runtime_error(fmt::format(
        "{}: cannot go on with this event file: it {} (the checkpoint recorded {} bytes)",
        path.string(), error ? "is missing" : fmt::format("has only {} bytes", size), bytes));
  }
  if (::truncate(path.c_str(), static_cast<off_t>(bytes)) != 0) {
    throw std::runtime_error(
        fmt::format("cannot cut {} back to {} bytes: {}", path.string(), bytes, strerror(errno)));
  }
}

TensorBoardWriter::~TensorBoardWriter() {
  try {
    flush();
  } catch (const std::exception&) {  // a destructor does not throw; flush() cut its part back
  }
}

void TensorBoardWriter::add_scalar(const std::string& tag, double value, std::int64_t step) {
  std::string summary_value;
  put_bytes(summary_value, 1, tag);
  put_key(summary_value, 2, 5);
  put_fixed(summary_value, static_cast<float>(value));
  std::string summary;
  put_bytes(summary, 1, summary_value);
  std::string e = event(now_seconds(), step);
  put_bytes(e, 5, summary);
  append_event(e);
}

void TensorBoardWriter::add_text(const std::string& tag, const std::string& text,
                                 std::int64_t step) {
  // Summary.Value{tag = 1, tensor = 8, metadata = 9}: a scalar string tensor
  // (TensorProto{dtype = 1: DT_STRING = 7, tensor_shape = 2: scalar,
  // string_val = 8}) that the "text" plugin (SummaryMetadata{plugin_data = 1:
  // PluginData{plugin_name = 1}}) shows.
  std::string plugin;
  put_bytes(plugin, 1, "text");
  std::string metadata;
  put_bytes(metadata, 1, plugin);
  std::string tensor;
  put_key(tensor, 1, 0);
  put_varint(tensor, 7);
  put_bytes(tensor, 2, "");
  put_bytes(tensor, 8, text);
  std::string summary_value;
  put_bytes(summary_value, 1, tag);
  put_bytes(summary_value, 8, tensor);
  put_bytes(summary_value, 9, metadata);
  std::string summary;
  put_bytes(summary, 1, summary_value);
  std::string e = event(now_seconds(), step);
  put_bytes(e, 5, summary);
  append_event(e);
}

void TensorBoardWriter::append_event(const std::string& data) {
  std::string length;
  put_fixed(length, static_cast<std::uint64_t>(data.size()));
  pending_ += length;
  put_fixed(pending_, masked(crc32c(length)));
  pending_ += data;
  put_fixed(pending_, masked(crc32c(data)));
  if (pending_.size() >= kPendingBytes) flush();
}

void TensorBoardWriter::flush() {
  if (pending_.empty()) return;
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), strerror(errno)));
  }
  std::size_t done = 0;
  while (done < pending_.size()) {
    const ssize_t wrote = ::write(fd, pending_.data() + done, pending_.size() - done);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) {
      const int cause = wrote < 0 ? errno : ENOSPC;
      // The file must end with a whole record: cut the part appended back off.
      (void)!::ftruncate(fd, static_cast<off_t>(written_));
      ::close(fd);
      throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), strerror(cause)));
    }
    done += static_cast<std::size_t>(wrote);
  }
  ::close(fd);
  written_ += pending_.size();
  pending_.clear();
}

std::vector<ScalarEvent> read_scalar_events(const std::filesystem::path& path) {
  const std::string content = read_text_file(path);
  std::vector<ScalarEvent> scalars;
  Reader file{content};
  try {
    while (!file.done()) {
      if (file.data.size() - file.at < 12) break;  // a cut last record
      const auto length_bytes = file.take(8);
      if (fixed<std::uint32_t>(file.take(4)) != masked(crc32c(length_bytes))) {
        throw std::runtime_error("length CRC mismatch");
      }
      const auto length = fixed<std::uint64_t>(length_bytes);
      if (length > file.data.size() - file.at || file.data.size() - file.at - length < 4) {
        break;  // a cut last record
      }
      const auto data = file.take(length);
      if (fixed<std::uint32_t>(file.take(4)) != masked(crc32c(data))) {
        throw std::runtime_error("data CRC mismatch");
      }
      Reader e{data};
      std::int64_t step = 0;
      std::vector<std::pair<std::string, double>> values;
      while (!e.done()) {
        const auto key = e.varint();
        const int field = static_cast<int>(key >> 3), wire = static_cast<int>(key & 7);
        if (field == 2 && wire == 0) {
          step = static_cast<std::int64_t>(e.varint());
        } else if (field == 5 && wire == 2) {
          Reader summary{e.take(e.varint())};
          while (!summary.done()) {
            const auto summary_key = summary.varint();
            if (summary_key != ((1 << 3) | 2)) {
              summary.skip(static_cast<int>(summary_key & 7));
              continue;
            }
            Reader value{summary.take(summary.varint())};
            std::string tag;
            std::optional<double> number;  // none: not a scalar (text)
            while (!value.done()) {
              const auto value_key = value.varint();
              if (value_key == ((1 << 3) | 2))
                tag = std::string(value.take(value.varint()));
              else if (value_key == ((2 << 3) | 5))
                number = fixed<float>(value.take(4));
              else
                value.skip(static_cast<int>(value_key & 7));
            }
            if (number) values.emplace_back(tag, *number);
          }
        } else {
          e.skip(wire);
        }
      }
      for (auto& [tag, number] : values) scalars.push_back({tag, number, step});
    }
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(path.string() + ": damaged event file: " + error.what());
  }
  return scalars;
}

}  // namespace rl
