#include "rl/numpy/random_state.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rl/serialize.hpp"

namespace rl::numpy {

RandomState::RandomState(std::uint64_t seed) : mt_(static_cast<std::uint32_t>(seed)) {
  if (seed > 0xffffffffULL) {
    throw std::invalid_argument("numpy's RandomState takes seeds below 2^32, got " +
                                std::to_string(seed));
  }
}

double RandomState::random_sample() {
  const std::uint32_t a = static_cast<std::uint32_t>(mt_()) >> 5;
  const std::uint32_t b = static_cast<std::uint32_t>(mt_()) >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

double RandomState::standard_normal() {
  if (has_gauss_) {
    has_gauss_ = false;
    return gauss_;
  }
  double x1 = 0, x2 = 0, r2 = 0;
  do {
    x1 = 2.0 * random_sample() - 1.0;
    x2 = 2.0 * random_sample() - 1.0;
    r2 = x1 * x1 + x2 * x2;
  } while (r2 >= 1.0 || r2 == 0.0);
  const double f = std::sqrt(-2.0 * std::log(r2) / r2);
  gauss_ = f * x1;
  has_gauss_ = true;
  return f * x2;
}

void RandomState::save(std::ostream& out) const {
  out << mt_ << ' ' << has_gauss_ << ' ';
  write_exact(out, gauss_);
}

void RandomState::load(std::istream& in) {
  in >> mt_ >> has_gauss_;
  gauss_ = read_exact(in);
  if (!in) throw std::runtime_error("numpy RandomState: malformed saved state");
}

}  // namespace rl::numpy
