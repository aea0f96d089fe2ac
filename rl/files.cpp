#include "rl/files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace rl {
namespace fs = std::filesystem;

namespace {
fs::path temporary_beside(const fs::path& path) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  return path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(getpid()));
}

void rename_into_place(const fs::path& temporary, const fs::path& path) {
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, error);
    throw std::runtime_error("cannot write " + path.string() + ": rename failed");
  }
}
}  // namespace

void write_file_atomically(const fs::path& path, std::string_view content) {
  const fs::path temporary = temporary_beside(path);
  {
    std::FILE* file = std::fopen(temporary.c_str(), "wb");
    if (!file) {
      throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
    }
    const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size() &&
                         std::fflush(file) == 0 && fsync(fileno(file)) == 0;
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed) {
      fs::remove(temporary);
      throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
    }
  }
  rename_into_place(temporary, path);
}

void write_via_temporary(const fs::path& path, const std::function<void(const fs::path&)>& writer) {
  const fs::path temporary = temporary_beside(path);
  writer(temporary);
  if (!fs::exists(temporary)) throw std::runtime_error("cannot write " + path.string());
  rename_into_place(temporary, path);
}

void write_json_file(const fs::path& path, const nlohmann::json& value) {
  write_file_atomically(path, value.dump(2) + "\n");
}

std::string read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::uint64_t whole_number(const nlohmann::json& object, const std::string& key) {
  const auto& value = object.at(key);
  if (!value.is_number_unsigned()) {
    throw std::invalid_argument(
        "\"" + key + "\" is " +
        (value.is_number() ? value.dump() : std::string(value.type_name())) +
        ", not a whole number");
  }
  return value.get<std::uint64_t>();
}

}  // namespace rl
