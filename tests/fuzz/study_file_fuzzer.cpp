// The hyperparameter study's file: parsed, or refused with a ConfigError.
#include <cstdint>

#include "rl/study/study_file.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto file = rl::study::parse_study_file(rl::fuzz::as_text(data, size), "fuzz.yaml");
    (void)file.spec().dump();
  } catch (const rl::ConfigError&) {
  }
  return 0;
}
