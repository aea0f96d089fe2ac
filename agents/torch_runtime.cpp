#include "agents/torch_runtime.hpp"

#include <torch/torch.h>

#include <stdexcept>
#include <string>

#include "rl/random.hpp"

namespace rl {

void set_torch_threads(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("threads must be at least 1, got " + std::to_string(threads));
  }
  torch::set_num_threads(threads);
  // The inter-op pool can be sized only before its first use; later calls keep it.
  static const bool inter_op_set = [threads] {
    torch::set_num_interop_threads(threads);
    return true;
  }();
  (void)inter_op_set;
}

void seed_torch(std::uint64_t run_seed) { torch::manual_seed(derive_seed(run_seed, "torch")); }

int torch_threads() { return torch::get_num_threads(); }

}  // namespace rl
