#pragma once
// LibTorch's files, written so that a full disk is an error. LibTorch's own
// file writers (OutputArchive::save_to(path), torch::save(value, path),
// Module::save(path)) do not check their writes: on a full disk they leave a
// short file and report nothing, and a checkpoint made of it would look whole.
// These serialise into memory and write through write_file_atomically, which
// checks every write and syncs: the file is whole and in place, or an error
// names it and the previous file is untouched. They are read the other way
// round: each file is read once and checked by our own reader
// (rl/torchscript_file.hpp) before LibTorch sees its bytes, policies
// (load_module) and a checkpoint's archives (load_archive, load_value) alike,
// since an archive is a TorchScript module too.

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
/// LibTorch sees it (rl/torchscript_file.hpp). Throws TorchFileError naming
/// the file: the check's reason, or LibTorch's first line if it refuses a file
/// the check let through.
torch::jit::Module load_module(const std::filesystem::path& path);

/// The archive (tensors and archives by name) that save_archive or save_value
/// wrote into `path`, checked as load_module checks a module; throws
/// TorchFileError the same way.
void load_archive(torch::serialize::InputArchive& archive, const std::filesystem::path& path);

/// What torch::save(value, path) writes (a tensor, a module's or an
/// optimizer's state), into `path`.
template <class Value>
void save_value(const Value& value, const std::filesystem::path& path) {
  std::ostringstream bytes;
  torch::save(value, bytes);
  write_file_atomically(path, bytes.str());
}

/// What save_value wrote into `path`, read into `value` (torch::load's
/// counterpart) through load_archive's checks.
template <class Value>
void load_value(Value& value, const std::filesystem::path& path) {
  torch::serialize::InputArchive archive;
  load_archive(archive, path);
  using torch::operator>>;  // a tensor's, which argument lookup does not find from here
  archive >> value;
}

}  // namespace rl
