#include "rl/random.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rl {
namespace {

// SplitMix64's finaliser: a bijective mix in which every input bit affects every
// output bit.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// FNV-1a: a stable hash of the stream name (std::hash is not stable across builds).
std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) hash = (hash ^ c) * 0x100000001b3ULL;
  return hash;
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t seed, std::string_view stream) {
  return mix64(mix64(seed) ^ fnv1a(stream));
}

std::uint64_t entropy_seed() {
  std::random_device device;
  return (static_cast<std::uint64_t>(device()) << 32) ^ device();
}

int uniform_int(Rng& rng, int n) {
  if (n <= 0)
    throw std::invalid_argument("uniform_int: n must be positive, got " + std::to_string(n));
  const auto range = static_cast<std::uint64_t>(n);
  // Multiply-shift maps a 32-bit draw onto [0, n); rejecting the few low products
  // that would make some outcomes one count more likely removes the bias.
  std::uint64_t product = (rng() >> 32) * range;
  auto low = static_cast<std::uint32_t>(product);
  if (low < range) {
    const auto threshold = static_cast<std::uint32_t>(-static_cast<std::uint32_t>(range) % range);
    while (low < threshold) {
      product = (rng() >> 32) * range;
      low = static_cast<std::uint32_t>(product);
    }
  }
  return static_cast<int>(product >> 32);
}

double standard_normal(Rng& rng) {
  double u, v, s;
  do {
    u = 2.0 * uniform01(rng) - 1.0;
    v = 2.0 * uniform01(rng) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  return u * std::sqrt(-2.0 * std::log(s) / s);
}

}  // namespace rl
