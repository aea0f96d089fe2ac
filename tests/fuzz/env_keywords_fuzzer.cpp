// Env keywords, as `--env ID --kw key=value` give them: the input's first line
// is an ID, each further line a keyword. The env is built and reset, or
// refused with std::invalid_argument.
#include <cstdint>
#include <sstream>

#include "envs/registry.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [id, rest] = rl::fuzz::first_line_and_rest(rl::fuzz::as_text(data, size));
  rl::Kwargs kwargs;
  std::istringstream lines(rest);
  for (std::string line; std::getline(lines, line);) {
    const auto equals = line.find('=');
    if (equals != std::string::npos) kwargs[line.substr(0, equals)] = line.substr(equals + 1);
  }
  try {
    if (rl::is_multi_agent(id)) {
      auto env = rl::make_multi_agent(id, kwargs);
      env->reset(0);
    } else {
      auto env = rl::make(id, kwargs);
      env->reset_flat(0);
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
