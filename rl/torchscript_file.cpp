#include "rl/torchscript_file.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

namespace rl {
namespace {

// Zip signatures and sizes (PKWARE's APPNOTE.TXT).
constexpr std::uint32_t kEndOfCentralDirectory = 0x06054b50;
constexpr std::uint32_t kZip64EndLocator = 0x07064b50;
constexpr std::uint32_t kZip64End = 0x06064b50;
constexpr std::uint32_t kCentralHeader = 0x02014b50;
constexpr std::uint32_t kLocalHeader = 0x04034b50;
constexpr std::size_t kEndSize = 22, kLocatorSize = 20, kZip64EndSize = 56;
constexpr std::size_t kCentralSize = 46, kLocalSize = 30;
constexpr std::uint16_t kZip64Extra = 0x0001;
constexpr std::uint16_t kStored = 0, kDeflated = 8;
// Far past any policy; a bound on what a reader would allocate.
constexpr std::uint64_t kMaxRecords = 100'000;
constexpr std::uint64_t kMaxRecordBytes = std::uint64_t{1} << 32;
// Deflate cannot shrink data more than about 1032 to 1.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

/// Zip's CRC-32 of `data` (zlib's).
std::uint32_t zip_crc32(std::string_view data) {
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t at = 0; at < data.size();) {
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(data.size() - at, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data.data() + at), chunk);
    at += chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

/// Inflates a deflated record 64 KiB at a time, never holding it whole: its
/// size and CRC-32, or nullopt if the stream is broken, grows past `at_most`
/// or does not end exactly at its last byte.
std::optional<std::pair<std::uint64_t, std::uint32_t>> inflated_size_and_crc(
    std::string_view compressed, std::uint64_t at_most) {
  z_stream stream{};
  if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) return std::nullopt;  // raw deflate, as in zip
  std::vector<Bytef> out(64 * 1024);
  std::size_t fed = 0;  // zlib takes at most 4 GiB of input at a time
  uLong crc = crc32(0L, Z_NULL, 0);
  std::uint64_t size = 0;
  int status = Z_OK;
  while (status == Z_OK) {
    if (stream.avail_in == 0 && fed < compressed.size()) {
      const std::size_t chunk = std::min<std::size_t>(compressed.size() - fed, 1u << 30);
      stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data() + fed));
      stream.avail_in = static_cast<uInt>(chunk);
      fed += chunk;
    }
    stream.next_out = out.data();
    stream.avail_out = static_cast<uInt>(out.size());
    status = inflate(&stream, Z_NO_FLUSH);
    const std::size_t produced = out.size() - stream.avail_out;
    crc = crc32(crc, out.data(), static_cast<uInt>(produced));
    size += produced;
    if (size > at_most) status = Z_DATA_ERROR;  // more than it claims: stop now
  }
  const bool whole = status == Z_STREAM_END && stream.avail_in == 0 && fed == compressed.size();
  inflateEnd(&stream);
  if (!whole) return std::nullopt;
  return std::pair{size, static_cast<std::uint32_t>(crc)};
}

/// Little-endian reads that throw instead of reading past the end.
class Bytes {
 public:
  Bytes(std::string_view data, const std::string& name) : data_(data), name_(name) {}
  std::size_t size() const { return data_.size(); }
  bool fits(std::uint64_t at, std::uint64_t length) const {
    return at <= data_.size() && length <= data_.size() - at;
  }
  template <class T>
  T read(std::uint64_t at, const char* what) const {
    require(at, sizeof(T), what);
    T value = 0;
    for (std::size_t k = 0; k < sizeof(T); ++k) {
      value |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(data_[at + k])) << (8 * k));
    }
    return value;
  }
  std::string_view slice(std::uint64_t at, std::uint64_t length, const char* what) const {
    require(at, length, what);
    return data_.substr(static_cast<std::size_t>(at), static_cast<std::size_t>(length));
  }
  [[noreturn]] void fail(const std::string& reason) const {
    throw TorchFileError(fmt::format("{}: not a TorchScript file: {}", name_, reason));
  }

 private:
  void require(std::uint64_t at, std::uint64_t length, const char* what) const {
    if (!fits(at, length)) {
      fail(fmt::format("{} at byte {} runs past the end of the file ({} bytes): cut short?", what,
                       at, data_.size()));
    }
  }
  std::string_view data_;
  const std::string& name_;
};

struct Directory {
  std::uint64_t entries = 0, offset = 0, size = 0;
  std::uint64_t end = 0;  ///< where the end records begin: the directory must end by then
};

Directory find_directory(const Bytes& file) {
  if (file.size() < kEndSize) file.fail("too short for a zip archive");
  // The end record is the last 22 bytes, unless a comment follows it.
  std::optional<std::uint64_t> end;
  const std::uint64_t last = file.size() - kEndSize;
  const std::uint64_t first = last > 0xFFFF ? last - 0xFFFF : 0;
  for (std::uint64_t at = last + 1; at-- > first;) {
    if (file.read<std::uint32_t>(at, "the end record") == kEndOfCentralDirectory &&
        at + kEndSize + file.read<std::uint16_t>(at + 20, "the end record") == file.size()) {
      end = at;
      break;
    }
  }
  if (!end) file.fail("no zip end record: not a zip archive, or cut short");
  if (file.read<std::uint16_t>(*end + 4, "the end record") != 0 ||
      file.read<std::uint16_t>(*end + 6, "the end record") != 0) {
    file.fail("a zip archive split over several disks");
  }
  Directory directory;
  directory.entries = file.read<std::uint16_t>(*end + 10, "the end record");
  directory.size = file.read<std::uint32_t>(*end + 12, "the end record");
  directory.offset = file.read<std::uint32_t>(*end + 16, "the end record");
  directory.end = *end;
  if (*end >= kLocatorSize &&
      file.read<std::uint32_t>(*end - kLocatorSize, "the zip64 locator") == kZip64EndLocator) {
    const auto at = file.read<std::uint64_t>(*end - kLocatorSize + 8, "the zip64 locator");
    if (!file.fits(at, kZip64EndSize) || at + kZip64EndSize > *end - kLocatorSize ||
        file.read<std::uint32_t>(at, "the zip64 end record") != kZip64End) {
      file.fail("the zip64 locator points at no zip64 end record");
    }
    directory.entries = file.read<std::uint64_t>(at + 32, "the zip64 end record");
    directory.size = file.read<std::uint64_t>(at + 40, "the zip64 end record");
    directory.offset = file.read<std::uint64_t>(at + 48, "the zip64 end record");
    directory.end = at;
  }
  if (directory.entries == 0) file.fail("an empty zip archive");
  if (directory.entries > kMaxRecords) {
    file.fail(fmt::format("{} records, more than {}", directory.entries, kMaxRecords));
  }
  if (!file.fits(directory.offset, directory.size) ||
      directory.offset + directory.size > directory.end) {
    file.fail("the central directory lies outside the file");
  }
  return directory;
}

struct Record {
  std::string name;
  std::uint16_t method = 0;
  std::uint32_t crc = 0;
  std::uint64_t compressed = 0, size = 0, local = 0;
  std::uint64_t data = 0;  ///< where its bytes begin, from the local header
};

/// Little-endian `bytes` bytes of `data` at `at` (the caller checked the bounds).
std::uint64_t little_endian(std::string_view data, std::size_t at, std::size_t bytes) {
  std::uint64_t value = 0;
  for (std::size_t k = 0; k < bytes; ++k) {
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(data[at + k])) << (8 * k);
  }
  return value;
}

/// Sizes and offset that did not fit in 32 bits are in the zip64 extra field.
void read_zip64_extra(const Bytes& file, std::string_view extra, Record& record) {
  std::size_t at = 0;
  while (at + 4 <= extra.size()) {
    const auto id = little_endian(extra, at, 2);
    const std::size_t length = little_endian(extra, at + 2, 2);
    if (at + 4 + length > extra.size()) file.fail(record.name + ": a cut extra field");
    if (id == kZip64Extra) {
      std::size_t next = at + 4;
      for (auto* value : {&record.size, &record.compressed, &record.local}) {
        if (*value != 0xFFFFFFFFu) continue;
        if (next + 8 > at + 4 + length) file.fail(record.name + ": a cut zip64 extra field");
        *value = little_endian(extra, next, 8);
        next += 8;
      }
    }
    at += 4 + length;
  }
}

/// A name safe to be a record: relative, no "..", no backslash or NUL.
bool safe_name(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.find('\\') != std::string::npos ||
      name.find('\0') != std::string::npos) {
    return false;
  }
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t slash = std::min(name.find('/', start), name.size());
    if (name.compare(start, slash - start, "..") == 0 && slash - start == 2) return false;
    start = slash + 1;
  }
  return true;
}

std::vector<Record> read_records(const Bytes& file, const Directory& directory) {
  std::vector<Record> records;
  std::uint64_t at = directory.offset;
  const std::uint64_t end = directory.offset + directory.size;
  for (std::uint64_t k = 0; k < directory.entries; ++k) {
    if (at + kCentralSize > end ||
        file.read<std::uint32_t>(at, "a directory entry") != kCentralHeader) {
      file.fail(fmt::format("directory entry {} of {} is not where the directory says", k + 1,
                            directory.entries));
    }
    Record record;
    const auto flags = file.read<std::uint16_t>(at + 8, "a directory entry");
    record.method = file.read<std::uint16_t>(at + 10, "a directory entry");
    record.crc = file.read<std::uint32_t>(at + 16, "a directory entry");
    record.compressed = file.read<std::uint32_t>(at + 20, "a directory entry");
    record.size = file.read<std::uint32_t>(at + 24, "a directory entry");
    const auto name_length = file.read<std::uint16_t>(at + 28, "a directory entry");
    const auto extra_length = file.read<std::uint16_t>(at + 30, "a directory entry");
    const auto comment_length = file.read<std::uint16_t>(at + 32, "a directory entry");
    record.local = file.read<std::uint32_t>(at + 42, "a directory entry");
    const std::uint64_t next = at + kCentralSize + name_length + extra_length + comment_length;
    if (next > end) file.fail(fmt::format("directory entry {} runs past the directory", k + 1));
    record.name = std::string(file.slice(at + kCentralSize, name_length, "a record name"));
    if (!safe_name(record.name)) file.fail(fmt::format("a record named '{}'", record.name));
    read_zip64_extra(
        file, file.slice(at + kCentralSize + name_length, extra_length, "an extra field"), record);
    if (flags & 0x1) file.fail(record.name + " is encrypted");
    if (record.method != kStored && record.method != kDeflated) {
      file.fail(
          fmt::format("{} is compressed with method {} (LibTorch reads stored and deflated "
                      "records)",
                      record.name, record.method));
    }
    records.push_back(std::move(record));
    at = next;
  }
  return records;
}

/// Finds a record's bytes through its local header, inside the records.
void locate_record(const Bytes& file, const Directory& directory, Record& record) {
  const auto& name = record.name;
  if (record.local + kLocalSize > directory.offset ||
      file.read<std::uint32_t>(record.local, "a local header") != kLocalHeader) {
    file.fail(name + ": its local header is not where the directory says");
  }
  const auto name_length = file.read<std::uint16_t>(record.local + 26, "a local header");
  const auto extra_length = file.read<std::uint16_t>(record.local + 28, "a local header");
  if (file.slice(record.local + kLocalSize, name_length, "a local header") != name) {
    file.fail(name + ": its local header names another record");
  }
  const auto local_flags = file.read<std::uint16_t>(record.local + 6, "a local header");
  if (file.read<std::uint16_t>(record.local + 8, "a local header") != record.method) {
    file.fail(name + ": its local header and the directory disagree on its compression");
  }
  // Without a data descriptor (flag 3) the local header repeats the CRC and
  // sizes (zip64 ones in its extra field, which is not read).
  const auto local_crc = file.read<std::uint32_t>(record.local + 14, "a local header");
  const auto local_compressed = file.read<std::uint32_t>(record.local + 18, "a local header");
  if (!(local_flags & 0x8) &&
      (local_crc != record.crc ||
       (local_compressed != 0xFFFFFFFFu && local_compressed != record.compressed))) {
    file.fail(name + ": its local header and the directory disagree on its CRC or size");
  }
  record.data = record.local + kLocalSize + name_length + extra_length;
  if (!file.fits(record.data, record.compressed) ||
      record.data + record.compressed > directory.offset) {
    file.fail(
        fmt::format("{}: its {} bytes run past the records (cut short?)", name, record.compressed));
  }
  if (record.size > kMaxRecordBytes)
    file.fail(fmt::format("{} claims {} bytes", name, record.size));
}

/// Checks a located record's bytes against its CRC-32 (and sizes).
void check_contents(const Bytes& file, const Record& record) {
  const auto& name = record.name;
  if (record.method == kStored) {
    if (record.compressed != record.size) {
      file.fail(name + ": a stored record whose two sizes differ");
    }
    if (zip_crc32(file.slice(record.data, record.size, "a record")) != record.crc) {
      file.fail(name + " fails its CRC-32: the file is damaged");
    }
  } else {
    if (record.size > kMaxDeflateRatio * record.compressed + 64) {
      file.fail(fmt::format("{}: {} deflated bytes cannot hold {}", name, record.compressed,
                            record.size));
    }
    const auto inflated =
        inflated_size_and_crc(file.slice(record.data, record.compressed, "a record"), record.size);
    if (!inflated) file.fail(name + ": its deflated bytes are damaged");
    if (inflated->first != record.size || inflated->second != record.crc) {
      file.fail(name + " fails its CRC-32: the file is damaged");
    }
  }
}

}  // namespace

void check_torchscript_bytes(std::string_view bytes, const std::string& name) {
  const Bytes file(bytes, name);
  const Directory directory = find_directory(file);
  auto records = read_records(file, directory);
  std::set<std::string> names;
  const std::string folder = records.front().name.substr(0, records.front().name.find('/'));
  for (auto& record : records) {
    if (!names.insert(record.name).second) file.fail("two records named " + record.name);
    if (record.name.size() <= folder.size() || record.name.compare(0, folder.size(), folder) != 0 ||
        record.name[folder.size()] != '/') {
      file.fail(fmt::format("record {} is outside the archive's folder '{}'", record.name, folder));
    }
    locate_record(file, directory, record);
  }
  // No two records share bytes; checked before any CRC, so that the work of
  // the CRCs is bounded by the file's size.
  std::sort(records.begin(), records.end(),
            [](const Record& a, const Record& b) { return a.local < b.local; });
  for (std::size_t k = 1; k < records.size(); ++k) {
    if (records[k].local < records[k - 1].data + records[k - 1].compressed) {
      file.fail(fmt::format("records {} and {} overlap", records[k - 1].name, records[k].name));
    }
  }
  for (const auto& record : records) check_contents(file, record);
  const auto find = [&](const std::string& leaf) -> const Record* {
    for (const auto& record : records) {
      if (record.name == folder + "/" + leaf) return &record;
    }
    return nullptr;
  };
  // Format versions from 6 on are written as .data/version, older ones as version.
  const Record* version_record = find(".data/version");
  if (!version_record) version_record = find("version");
  if (!find("data.pkl") || !version_record) {
    file.fail(fmt::format("no {}/data.pkl or no version record: not a PyTorch archive", folder));
  }
  if (!find("constants.pkl")) {
    file.fail(fmt::format(
        "no {}/constants.pkl: a file torch.save wrote, not a TorchScript module (save a policy "
        "with torch.jit.save of a scripted or traced module)",
        folder));
  }
  const Record& version = *version_record;
  if (version.method != kStored || version.size > 16)
    file.fail("its version record is not a number");
  std::string text(file.slice(version.data, version.size, "the version"));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) {
    text.pop_back();
  }
  const bool digits =
      !text.empty() && text.size() <= 6 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const int number = digits ? std::stoi(text) : -1;
  if (number < kMinTorchScriptVersion || number > kMaxTorchScriptVersion) {
    file.fail(fmt::format("format version '{}'; LibTorch 1.13 reads {} to {}", text,
                          kMinTorchScriptVersion, kMaxTorchScriptVersion));
  }
}

}  // namespace rl
