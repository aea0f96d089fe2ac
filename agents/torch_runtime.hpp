#pragma once
// LibTorch's global settings, set once per run: the thread count (always explicit,
// so reported timings say what they used) and the torch seed, derived from the
// run's one seed.

#include <cstdint>

namespace rl {

/// Sets LibTorch's intra-op and inter-op thread counts; throws if `threads` < 1.
void set_torch_threads(int threads);
/// Seeds torch's default generator from the run seed's "torch" stream.
void seed_torch(std::uint64_t run_seed);
/// The intra-op thread count in force.
int torch_threads();

}  // namespace rl
