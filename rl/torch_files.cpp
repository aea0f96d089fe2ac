#include "rl/torch_files.hpp"

#include <fmt/format.h>

namespace rl {

void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path) {
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file_atomically(path, bytes.str());
}

void save_module(const torch::jit::Module& module, const std::filesystem::path& path) {
  std::ostringstream bytes;
  module.save(bytes);
  write_file_atomically(path, bytes.str());
}

namespace {

/// The bytes of the LibTorch file at `path`, checked (one read: the bytes
/// checked are the bytes LibTorch gets).
std::string checked_bytes(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw TorchFileError(path.string() + ": no such file");
  }
  std::string bytes = read_text_file(path);
  check_torchscript_bytes(bytes, path.string());
  return bytes;
}

/// LibTorch's refusal of a file the check let through, as TorchFileError
/// naming the file (c10::Error's first line, or the TorchScript parser's).
[[noreturn]] void rethrow_refusal(const std::exception& refused, const std::filesystem::path& path,
                                  const char* what_it_is) {
  const auto* torch_error = dynamic_cast<const c10::Error*>(&refused);
  const std::string what = torch_error ? torch_error->what_without_backtrace() : refused.what();
  throw TorchFileError(fmt::format("{}: LibTorch cannot load this {}: {}", path.string(),
                                   what_it_is, what.substr(0, what.find('\n'))));
}

}  // namespace

torch::jit::Module load_module(const std::filesystem::path& path) {
  const std::string bytes = checked_bytes(path);
  std::istringstream in(bytes);
  try {
    return torch::jit::load(in);
  } catch (const std::exception& refused) {
    rethrow_refusal(refused, path, "TorchScript file");
  }
}

void load_archive(torch::serialize::InputArchive& archive, const std::filesystem::path& path) {
  // The file is in memory once, while LibTorch copies its tensors out (a
  // replay buffer's archive is its size twice at the peak).
  const std::string bytes = checked_bytes(path);
  try {
    archive.load_from(bytes.data(), bytes.size());
  } catch (const std::exception& refused) {
    rethrow_refusal(refused, path, "archive");
  }
}

}  // namespace rl
