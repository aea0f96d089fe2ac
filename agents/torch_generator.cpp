#include "agents/torch_generator.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <mutex>
#include <stdexcept>

namespace rl {

at::Generator make_cpu_generator(std::uint64_t seed) {
  return at::make_generator<at::CPUGeneratorImpl>(seed);
}

void with_generator(at::Generator& generator, const std::function<void()>& build) {
  // A build that builds another agent would wait on itself below.
  thread_local bool lending_here = false;
  if (lending_here) {
    throw std::logic_error(
        "a network's construction (make_network()) built another agent's network; build "
        "agents one after another");
  }
  // Not the generator's own mutex: the initialisers lock that one while drawing.
  static std::mutex lending;
  std::lock_guard<std::mutex> lock(lending);
  lending_here = true;
  struct Clear {
    bool& flag;
    ~Clear() { flag = false; }
  } clear{lending_here};
  at::Generator global = at::detail::getDefaultCPUGenerator();
  const auto saved = global.get_state();
  struct Restore {
    at::Generator& global;
    at::Generator& lent;
    const at::Tensor& saved;
    ~Restore() {
      lent.set_state(global.get_state());
      global.set_state(saved);
    }
  };
  global.set_state(generator.get_state());
  Restore restore{global, generator, saved};
  build();
}

}  // namespace rl
