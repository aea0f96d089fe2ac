// The Q-table file a tabular run saves: loaded, or refused with a
// std::runtime_error naming the file and line.
#include <cstdint>
#include <stdexcept>

#include "agents/tabular/q_table_file.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = rl::fuzz::scratch_folder() / "q_table.csv";
  rl::fuzz::write_bytes(file, rl::fuzz::as_text(data, size));
  try {
    (void)rl::load_q_table(file);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
