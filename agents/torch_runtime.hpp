#pragma once
// LibTorch's global setting that every run sets explicitly: the thread count, so
// reported timings say what they used. (Agents draw their weights from
// generators of their own: agents/torch_generator.hpp.)

namespace rl {

/// Sets LibTorch's intra-op and inter-op thread counts, and OpenBLAS's own pool;
/// throws if `threads` < 1.
void set_torch_threads(int threads);

}  // namespace rl
