#include "rl/checkpoint_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "rl/crc32c.hpp"
#include "rl/files.hpp"

namespace rl {
namespace fs = std::filesystem;

namespace {

struct FileFacts {
  std::uintmax_t bytes = 0;
  std::uint32_t crc = 0;
};

// A file descriptor closed on every path out.
class FileHandle {
 public:
  FileHandle(const fs::path& path, int flags) : fd_(::open(path.c_str(), flags | O_CLOEXEC)) {}
  ~FileHandle() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileHandle(const FileHandle&) = delete;
  FileHandle& operator=(const FileHandle&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

// Reads `path` through, for its size and checksum; with `sync`, also forces it
// to the disk (a file LibTorch wrote is not synced by LibTorch).
FileFacts read_facts(const fs::path& path, const fs::path& shown, bool sync) {
  FileHandle file(path, O_RDONLY);
  if (file.fd() < 0) {
    throw std::runtime_error(
        fmt::format("cannot read {}: {}", shown.string(), std::strerror(errno)));
  }
  FileFacts facts;
  Crc32c crc;
  std::vector<char> buffer(1 << 20);
  for (;;) {
    const ssize_t got = ::read(file.fd(), buffer.data(), buffer.size());
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      throw std::runtime_error(
          fmt::format("cannot read {}: {}", shown.string(), std::strerror(errno)));
    }
    if (got == 0) break;
    crc.update(buffer.data(), static_cast<std::size_t>(got));
    facts.bytes += static_cast<std::uintmax_t>(got);
  }
  if (sync && ::fsync(file.fd()) != 0) {
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", shown.string(), std::strerror(errno)));
  }
  facts.crc = crc.value();
  return facts;
}

void sync_folder(const fs::path& dir) {
  FileHandle folder(dir, O_RDONLY | O_DIRECTORY);
  if (folder.fd() < 0 || ::fsync(folder.fd()) != 0) {
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", dir.string(), std::strerror(errno)));
  }
}

std::string hex(std::uint32_t value) { return fmt::format("{:08x}", value); }

// Every regular file under `dir`, as paths relative to it, in a fixed order.
std::vector<fs::path> files_under(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), dir));
  }
  std::sort(files.begin(), files.end());
  return files;
}

void write_manifest(const fs::path& folder, const fs::path& shown) {
  nlohmann::json files = nlohmann::json::array();
  for (const auto& name : files_under(folder)) {
    if (name == kCheckpointManifest) continue;
    const auto facts = read_facts(folder / name, shown / name, /*sync=*/true);
    files.push_back(
        {{"file", name.generic_string()}, {"bytes", facts.bytes}, {"crc32c", hex(facts.crc)}});
  }
  write_file_atomically(folder / kCheckpointManifest,
                        nlohmann::json{{"format", 1}, {"files", files}}.dump(1) + "\n");
  sync_folder(folder);
}

// Swaps `fresh` in for `dir` in one step where the file system can (Linux's
// renameat2 with RENAME_EXCHANGE); `fresh` then holds the previous folder.
// Elsewhere: the previous folder is moved to `previous` first, so that a crash
// between the two renames leaves it there for verify_checkpoint_folder.
void swap_in(const fs::path& fresh, const fs::path& dir, const fs::path& previous) {
  if (!fs::exists(dir)) {
    fs::rename(fresh, dir);
    return;
  }
#ifdef RENAME_EXCHANGE
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(fresh);
    return;
  }
#endif
  fs::remove_all(previous);
  fs::rename(dir, previous);
  fs::rename(fresh, dir);
  fs::remove_all(previous);
}

[[noreturn]] void refuse(const fs::path& file, const std::string& why) {
  throw std::runtime_error(fmt::format(
      "{} {}: the checkpoint is damaged or incomplete and cannot be resumed", file.string(), why));
}

}  // namespace

void write_checkpoint_folder(const fs::path& dir,
                             const std::function<void(const fs::path&)>& writer) {
  const fs::path fresh = dir.string() + ".tmp";
  const fs::path previous = dir.string() + ".old";
  std::error_code ignored;
  try {
    fs::remove_all(fresh);
    fs::create_directories(fresh);
    writer(fresh);
    write_manifest(fresh, dir);
    swap_in(fresh, dir, previous);
    if (dir.has_parent_path()) sync_folder(dir.parent_path());
  } catch (const std::exception& error) {
    fs::remove_all(fresh, ignored);  // a full disk gets its space back
    const std::string why = error.what();
    throw std::runtime_error(
        fs::exists(dir / kCheckpointManifest, ignored)
            ? fmt::format("{} (the last whole checkpoint, {}, is kept)", why, dir.string())
            : why);
  }
}

void verify_checkpoint_folder(const fs::path& dir) {
  const fs::path previous = dir.string() + ".old";
  if (!fs::exists(dir) && fs::exists(previous / kCheckpointManifest)) fs::rename(previous, dir);
  const fs::path manifest_file = dir / kCheckpointManifest;
  if (!fs::exists(dir)) throw std::runtime_error(dir.string() + ": no checkpoint here");
  if (!fs::exists(manifest_file)) refuse(manifest_file, "is missing");
  nlohmann::json manifest;
  const auto number = [&](const nlohmann::json& object, const char* key) {
    try {
      return whole_number(object, key);
    } catch (const std::invalid_argument& error) {
      refuse(manifest_file, fmt::format("is malformed ({})", error.what()));
    }
  };
  try {
    manifest = nlohmann::json::parse(read_text_file(manifest_file));
    const auto format = number(manifest, "format");
    if (format != 1)
      refuse(manifest_file, fmt::format("has format {}, this build reads 1", format));
    for (const auto& entry : manifest.at("files")) {
      const fs::path name = entry.at("file").get<std::string>();
      const auto bytes = number(entry, "bytes");
      const auto crc = entry.at("crc32c").get<std::string>();
      if (name.empty() || name.is_absolute() || name.lexically_normal() != name ||
          *name.begin() == "..") {
        refuse(manifest_file, fmt::format("lists a file outside the folder ('{}')", name.string()));
      }
      const fs::path file = dir / name;
      std::error_code error;
      if (!fs::is_regular_file(file, error)) refuse(file, "is missing");
      const auto size = fs::file_size(file, error);
      if (error || size != bytes) {
        refuse(file, fmt::format("has {} bytes, the manifest says {} (truncated or overwritten)",
                                 size, bytes));
      }
      const auto facts = read_facts(file, file, /*sync=*/false);
      if (hex(facts.crc) != crc) {
        refuse(file,
               fmt::format("has checksum {}, the manifest says {} (damaged)", hex(facts.crc), crc));
      }
    }
  } catch (const nlohmann::json::exception& error) {
    refuse(manifest_file, fmt::format("is malformed ({})", error.what()));
  }
}

}  // namespace rl
