#include "rl/numpy/generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rl/random.hpp"

namespace rl::numpy {
namespace {

// SeedSequence's hash constants (numpy/random/bit_generator.pyx).
constexpr std::uint32_t kInitA = 0x43b0d7e5;
constexpr std::uint32_t kMultA = 0x931e8875;
constexpr std::uint32_t kInitB = 0x8b51f9dd;
constexpr std::uint32_t kMultB = 0x58f38ded;
constexpr std::uint32_t kMixMultL = 0xca01f9dd;
constexpr std::uint32_t kMixMultR = 0x4973f715;
constexpr int kXShift = 16;
constexpr std::size_t kPoolSize = 4;

std::uint32_t hashmix(std::uint32_t value, std::uint32_t& hash_const) {
  value ^= hash_const;
  hash_const *= kMultA;
  value *= hash_const;
  value ^= value >> kXShift;
  return value;
}

std::uint32_t mix(std::uint32_t x, std::uint32_t y) {
  std::uint32_t result = kMixMultL * x - kMixMultR * y;
  result ^= result >> kXShift;
  return result;
}

std::vector<std::uint32_t> words_of(std::uint64_t seed) {
  std::vector<std::uint32_t> words{static_cast<std::uint32_t>(seed)};
  if (seed >> 32) words.push_back(static_cast<std::uint32_t>(seed >> 32));
  return words;
}

constexpr Uint128 kMultiplier =
    (static_cast<Uint128>(0x2360ED051FC65DA4ULL) << 64) | 0x4385DF649FCCF645ULL;

}  // namespace

SeedSequence::SeedSequence(std::uint64_t seed) : SeedSequence(words_of(seed)) {}

SeedSequence::SeedSequence(std::vector<std::uint32_t> entropy) : pool_(kPoolSize, 0) {
  if (entropy.empty()) entropy.push_back(0);  // numpy's coercion of the integer 0
  std::uint32_t hash_const = kInitA;
  for (std::size_t i = 0; i < kPoolSize; ++i) {
    pool_[i] = hashmix(i < entropy.size() ? entropy[i] : 0, hash_const);
  }
  for (std::size_t src = 0; src < kPoolSize; ++src) {
    for (std::size_t dst = 0; dst < kPoolSize; ++dst) {
      if (src != dst) pool_[dst] = mix(pool_[dst], hashmix(pool_[src], hash_const));
    }
  }
  for (std::size_t src = kPoolSize; src < entropy.size(); ++src) {
    for (std::size_t dst = 0; dst < kPoolSize; ++dst) {
      pool_[dst] = mix(pool_[dst], hashmix(entropy[src], hash_const));
    }
  }
}

std::vector<std::uint32_t> SeedSequence::generate_state32(std::size_t n) const {
  std::vector<std::uint32_t> state(n);
  std::uint32_t hash_const = kInitB;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t value = pool_[i % kPoolSize];
    value ^= hash_const;
    hash_const *= kMultB;
    value *= hash_const;
    value ^= value >> kXShift;
    state[i] = value;
  }
  return state;
}

std::vector<std::uint64_t> SeedSequence::generate_state64(std::size_t n) const {
  const auto words = generate_state32(2 * n);
  std::vector<std::uint64_t> state(n);
  for (std::size_t i = 0; i < n; ++i) {
    state[i] = static_cast<std::uint64_t>(words[2 * i]) |
               (static_cast<std::uint64_t>(words[2 * i + 1]) << 32);  // little-endian pairs
  }
  return state;
}

Pcg64::Pcg64(const SeedSequence& seed) {
  const auto words = seed.generate_state64(4);
  const Uint128 initial = (static_cast<Uint128>(words[0]) << 64) | words[1];
  const Uint128 sequence = (static_cast<Uint128>(words[2]) << 64) | words[3];
  // pcg_setseq_128_srandom_r: state 0, the odd increment, a step, the seed added, a step.
  increment_ = (sequence << 1) | 1;
  state_ = 0;
  state_ = state_ * kMultiplier + increment_;
  state_ += initial;
  state_ = state_ * kMultiplier + increment_;
}

std::uint64_t Pcg64::next64() {
  state_ = state_ * kMultiplier + increment_;
  const auto rotation = static_cast<unsigned>(state_ >> 122);
  const std::uint64_t folded =
      static_cast<std::uint64_t>(state_ >> 64) ^ static_cast<std::uint64_t>(state_);
  return (folded >> rotation) | (folded << ((64 - rotation) & 63));
}

std::uint32_t Pcg64::next32() {
  if (has_half_) {
    has_half_ = false;
    return half_;
  }
  const std::uint64_t next = next64();
  has_half_ = true;
  half_ = static_cast<std::uint32_t>(next >> 32);
  return static_cast<std::uint32_t>(next);
}

void Pcg64::save(std::ostream& out) const {
  out << static_cast<std::uint64_t>(state_ >> 64) << ' ' << static_cast<std::uint64_t>(state_)
      << ' ' << static_cast<std::uint64_t>(increment_ >> 64) << ' '
      << static_cast<std::uint64_t>(increment_) << ' ' << has_half_ << ' ' << half_ << ' ';
}

void Pcg64::load(std::istream& in) {
  std::uint64_t state_high = 0, state_low = 0, increment_high = 0, increment_low = 0;
  in >> state_high >> state_low >> increment_high >> increment_low >> has_half_ >> half_;
  if (!in || (increment_low & 1) == 0) {
    throw std::runtime_error("numpy PCG64: malformed saved state");
  }
  state_ = (static_cast<Uint128>(state_high) << 64) | state_low;
  increment_ = (static_cast<Uint128>(increment_high) << 64) | increment_low;
}

double Generator::random() {
  return static_cast<double>(bits_.next64() >> 11) * (1.0 / 9007199254740992.0);
}

std::int64_t Generator::integers(std::int64_t low, std::int64_t high) {
  if (high <= low) {
    throw std::invalid_argument("integers: high must be above low, got [" + std::to_string(low) +
                                ", " + std::to_string(high) + ")");
  }
  const std::uint64_t range =
      static_cast<std::uint64_t>(high) - static_cast<std::uint64_t>(low) - 1;  // inclusive
  const auto offset = [&](std::uint64_t draw) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(low) + draw);
  };
  if (range == 0) return low;
  if (range <= 0xFFFFFFFFULL) {
    auto next32 = [&] { return bits_.next32(); };
    if (range == 0xFFFFFFFFULL) return offset(next32());
    const auto excluded = static_cast<std::uint32_t>(range + 1);
    std::uint64_t m = static_cast<std::uint64_t>(next32()) * excluded;
    auto leftover = static_cast<std::uint32_t>(m);
    if (leftover < excluded) {
      const std::uint32_t threshold = (0xFFFFFFFFU - static_cast<std::uint32_t>(range)) % excluded;
      while (leftover < threshold) {
        m = static_cast<std::uint64_t>(next32()) * excluded;
        leftover = static_cast<std::uint32_t>(m);
      }
    }
    return offset(m >> 32);
  }
  if (range == 0xFFFFFFFFFFFFFFFFULL) return offset(bits_.next64());
  const std::uint64_t excluded = range + 1;
  Uint128 m = static_cast<Uint128>(bits_.next64()) * excluded;
  auto leftover = static_cast<std::uint64_t>(m);
  if (leftover < excluded) {
    const std::uint64_t threshold = (0xFFFFFFFFFFFFFFFFULL - range) % excluded;
    while (leftover < threshold) {
      m = static_cast<Uint128>(bits_.next64()) * excluded;
      leftover = static_cast<std::uint64_t>(m);
    }
  }
  return offset(static_cast<std::uint64_t>(m >> 64));
}

std::uint64_t Generator::interval(std::uint64_t max) {
  if (max == 0) return 0;
  std::uint64_t mask = max;
  for (int shift : {1, 2, 4, 8, 16, 32}) mask |= mask >> shift;
  std::uint64_t value = 0;
  if (max <= 0xFFFFFFFFULL) {
    do {
      value = bits_.next32() & mask;
    } while (value > max);
  } else {
    do {
      value = bits_.next64() & mask;
    } while (value > max);
  }
  return value;
}

std::vector<std::int64_t> Generator::permutation(std::int64_t n) {
  if (n < 0) throw std::invalid_argument("permutation: n must be >= 0, got " + std::to_string(n));
  std::vector<std::int64_t> values(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) values[static_cast<std::size_t>(i)] = i;
  shuffle(values);
  return values;
}

std::int64_t Generator::choice(const std::vector<double>& p) {
  if (p.empty()) throw std::invalid_argument("choice: p is empty");
  double sum = 0;
  for (double q : p) {
    if (!(q >= 0) || !std::isfinite(q)) {
      throw std::invalid_argument("choice: probabilities must be finite and >= 0");
    }
    sum += q;
  }
  if (std::abs(sum - 1.0) > std::sqrt(std::numeric_limits<double>::epsilon())) {
    throw std::invalid_argument("choice: probabilities do not sum to 1 (they sum to " +
                                std::to_string(sum) + ")");
  }
  std::vector<double> cdf(p.size());
  double running = 0;
  for (std::size_t i = 0; i < p.size(); ++i) cdf[i] = running += p[i];
  for (double& c : cdf) c /= cdf.back();
  const double u = random();
  const auto above = std::upper_bound(cdf.begin(), cdf.end(), u);  // searchsorted side="right"
  return static_cast<std::int64_t>(above - cdf.begin());
}

Generator& EnvRandom::reset(std::optional<std::uint64_t> seed) {
  if (seed || !generator_) generator_.emplace(seed ? *seed : entropy_seed());
  return *generator_;
}

Generator& EnvRandom::operator*() {
  if (!generator_) throw std::logic_error("EnvRandom: a draw before the first reset");
  return *generator_;
}

void EnvRandom::save(std::ostream& out) const {
  out << generator_.has_value() << ' ';
  if (generator_) generator_->save(out);
}

void EnvRandom::load(std::istream& in) {
  bool made = false;
  in >> made;
  if (!in) throw std::runtime_error("EnvRandom: malformed saved state");
  if (!made) {
    generator_.reset();
    return;
  }
  generator_.emplace(0);
  generator_->load(in);
}

}  // namespace rl::numpy
