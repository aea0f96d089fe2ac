// A checkpoint folder's manifest: the input is manifest.json beside a few real
// files (and a subfolder); the folder is accepted or refused with a
// std::runtime_error, and never read outside itself.
#include <cstdint>
#include <stdexcept>

#include "rl/checkpoint_folder.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto folder = rl::fuzz::scratch_folder() / "checkpoint";
  static const bool made = [&] {
    std::filesystem::create_directories(folder / "best");
    rl::fuzz::write_bytes(folder / "state.txt", "dqn 4400 1100\n");
    rl::fuzz::write_bytes(folder / "learner.pt", std::string(3000, 'w'));
    rl::fuzz::write_bytes(folder / "best" / "policy.pt", "best");
    return true;
  }();
  (void)made;
  rl::fuzz::write_bytes(folder / rl::kCheckpointManifest, rl::fuzz::as_text(data, size));
  try {
    rl::verify_checkpoint_folder(folder);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
