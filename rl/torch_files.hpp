#pragma once
// LibTorch's files, written so that a full disk is an error. LibTorch's own
// file writers (OutputArchive::save_to(path), torch::save(value, path),
// Module::save(path)) do not check their writes: on a full disk they leave a
// short file and report nothing, and a checkpoint made of it would look whole.
// These serialise into memory and write through write_file_atomically, which
// checks every write and syncs: the file is whole and in place, or an error
// names it and the previous file is untouched. TorchScript files are read the
// other way round: checked by our own reader first (load_module).

#include <torch/script.h>
#include <torch/serialize.h>

#include <filesystem>
#include <sstream>

#include "rl/files.hpp"
#include "rl/torchscript_file.hpp"

namespace rl {

/// An archive (tensors by name) into `path`.
void save_archive(torch::serialize::OutputArchive& archive, const std::filesystem::path& path);

/// A TorchScript module into `path`.
void save_module(const torch::jit::Module& module, const std::filesystem::path& path);

/// The TorchScript module in `path`, read by check_torchscript_bytes() before
/// LibTorch sees it (rl/torchscript_file.hpp). Throws PolicyFileError naming
/// the file: the check's reason, or LibTorch's first line if it refuses a file
/// the check let through.
torch::jit::Module load_module(const std::filesystem::path& path);

/// What torch::save(value, path) writes (a tensor, a module's or an
/// optimizer's state), into `path`.
template <class Value>
void save_value(const Value& value, const std::filesystem::path& path) {
  std::ostringstream bytes;
  torch::save(value, bytes);
  write_file_atomically(path, bytes.str());
}

}  // namespace rl
