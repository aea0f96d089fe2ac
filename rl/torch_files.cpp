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

torch::jit::Module load_module(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw PolicyFileError(path.string() + ": no such file");
  }
  // One read: the bytes checked are the bytes LibTorch gets.
  const std::string bytes = read_text_file(path);
  check_torchscript_bytes(bytes, path.string());
  std::istringstream in(bytes);
  try {
    return torch::jit::load(in);
  } catch (const std::exception& refused) {  // c10::Error, or the TorchScript parser's own
    const auto* torch_error = dynamic_cast<const c10::Error*>(&refused);
    const std::string what = torch_error ? torch_error->what_without_backtrace() : refused.what();
    throw PolicyFileError(fmt::format("{}: LibTorch cannot load this TorchScript file: {}",
                                      path.string(), what.substr(0, what.find('\n'))));
  }
}

}  // namespace rl
