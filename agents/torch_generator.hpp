#pragma once
// Generators an agent owns, and module initialisation that draws from them.
//
// LibTorch 1.13's torch::nn::init functions (and so every module constructor)
// take no generator: they draw from torch's one default CPU generator. An agent
// that seeded that global generator would make its weights depend on what ran
// before it in the process, and would change what runs after it. Instead the
// agent keeps a generator of its own for initialisation and lends it to the
// default slot for the duration of one build (its state is copied in, and the
// advanced state copied back out), under a lock so that two threads building
// agents at once do not mix their draws. Two agents built in one process, in
// either order, get the weights each gets alone.

#include <ATen/core/Generator.h>

#include <cstdint>
#include <functional>

namespace rl {

/// A CPU generator seeded with `seed` (the state torch::manual_seed(seed) gives).
at::Generator make_cpu_generator(std::uint64_t seed);

/// Runs `build` with `generator` standing in for torch's default CPU generator;
/// the default generator's own state is put back afterwards, also on an exception.
void with_generator(at::Generator& generator, const std::function<void()>& build);

}  // namespace rl
