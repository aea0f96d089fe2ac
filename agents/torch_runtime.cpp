#include "agents/torch_runtime.hpp"

#include <dlfcn.h>
#include <torch/torch.h>

#include <stdexcept>
#include <string>

namespace rl {

namespace {
// Debian's LibTorch does its matrix products in OpenBLAS, whose pthread build keeps
// a thread pool of its own, sized by the CPUs it may run on and untouched by
// torch::set_num_threads. Left alone, a run pinned to one core and an unpinned run
// sum in different orders and end with different numbers; so set it too, when the
// loaded BLAS is OpenBLAS.
void set_openblas_threads(int threads) {
  using Setter = void (*)(int);
  if (auto setter = reinterpret_cast<Setter>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    setter(threads);
  }
}
}  // namespace

void set_torch_threads(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("threads must be at least 1, got " + std::to_string(threads));
  }
  torch::set_num_threads(threads);
  set_openblas_threads(threads);
  // The inter-op pool can be sized only before its first use; later calls keep it.
  static const bool inter_op_set = [threads] {
    torch::set_num_interop_threads(threads);
    return true;
  }();
  (void)inter_op_set;
}

}  // namespace rl
