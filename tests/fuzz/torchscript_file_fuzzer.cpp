// A policy file or a checkpoint's archive, as our own checks read it before
// LibTorch does: accepted, or refused with a TorchFileError; never read
// outside its bytes, and never an allocation its size does not bound. (Files
// the check accepts are loaded by LibTorch in TorchScriptFile_Unit, which
// LibTorch's build can link.)
#include <cstdint>

#include "rl/torchscript_file.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rl::check_torchscript_bytes(rl::fuzz::as_text(data, size), "policy.pt");
  } catch (const rl::TorchFileError&) {
  }
  return 0;
}
