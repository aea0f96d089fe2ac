#pragma once
// Random numbers with one owner each: every env, agent and buffer holds its own
// generator, derived from the run's one seed, so a run is reproducible and no
// component's draws depend on another's.

#include <cstdint>
#include <random>
#include <string_view>

namespace rl {

/// The generator type owned by envs, agents and buffers.
using Rng = std::mt19937_64;

/// A 64-bit seed for the stream named `stream` of a run seeded `seed`: the same
/// pair always gives the same seed, different names give unrelated seeds.
std::uint64_t derive_seed(std::uint64_t seed, std::string_view stream);

/// A seed from the operating system's entropy, for envs reset without a seed
/// (as Gymnasium does).
std::uint64_t entropy_seed();

/// Uniform double in [0, 1) with 53 random bits. Written out rather than taken
/// from <random>'s distributions, whose output differs between standard libraries.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
int uniform_int(Rng& rng, int n);

/// Standard normal draw (Marsaglia's polar method; one of each pair is kept).
double standard_normal(Rng& rng);

}  // namespace rl
