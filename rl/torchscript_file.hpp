#pragma once
// What a TorchScript file must be before LibTorch reads it. torch.jit.save
// writes a zip archive (PyTorch's own layout: every record under one folder,
// "<name>/data.pkl", "<name>/constants.pkl", "<name>/version", "<name>/code/...",
// "<name>/data/<k>" for tensors; stored records 64-byte aligned, code deflated;
// zip64 end records). LibTorch's reader trusts far more of a file than it
// checks, so a policy file from a user's disk is read here first, without
// LibTorch: the zip structure (end records, central directory, local headers,
// every record inside the file and apart from the others), safe names, the
// CRC-32 of every record (deflated ones are inflated for it, 64 KiB at a time,
// after their sizes are checked against a decompression bomb: LibTorch 1.13
// reads deflated records without checking their CRC, and flipped bytes in one
// were found to crash it), the records a TorchScript module has, and a format
// version LibTorch 1.13 reads (1 to 10). A cut, damaged or foreign file is refused by name with
// the reason. What this does not judge is the meaning of whole, well-formed
// records (the pickled objects and the code): those go to LibTorch's own checks.

#include <stdexcept>
#include <string>
#include <string_view>

namespace rl {

/// A LibTorch file (a policy, a checkpoint's archive) that LibTorch cannot read.
class TorchFileError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The format versions LibTorch 1.13 reads (caffe2/serialize/versions.h).
inline constexpr int kMinTorchScriptVersion = 1;
inline constexpr int kMaxTorchScriptVersion = 10;

/// Checks a policy file's bytes; throws TorchFileError "<name>: <reason>"
/// unless they are a whole TorchScript archive (see above). rl::load_module
/// reads a file once and checks what it read (rl/torch_files.hpp).
void check_torchscript_bytes(std::string_view bytes, const std::string& name);

}  // namespace rl
