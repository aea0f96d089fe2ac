#pragma once
// Exact text serialisation for checkpoints: doubles as their 64 bits (so a
// resumed run continues bit for bit) and generators in the standard library's
// own text form.

#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>

namespace rl {

inline void write_exact(std::ostream& out, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  out << bits << ' ';
}

inline double read_exact(std::istream& in) {
  std::uint64_t bits = 0;
  in >> bits;
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace rl
