#include "rl/crc32c.hpp"

#include <array>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define RL_CRC32C_HARDWARE 1
#include <nmmintrin.h>
#endif

namespace rl {
namespace {

constexpr std::uint32_t kReflectedPolynomial = 0x82f63b78u;

const std::array<std::uint32_t, 256>& crc_table() {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ kReflectedPolynomial : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

std::uint32_t update_by_table(std::uint32_t state, const unsigned char* bytes, std::size_t size) {
  const auto& table = crc_table();
  for (std::size_t i = 0; i < size; ++i) state = table[(state ^ bytes[i]) & 0xff] ^ (state >> 8);
  return state;
}

#ifdef RL_CRC32C_HARDWARE
__attribute__((target("sse4.2"))) std::uint32_t update_by_instruction(std::uint32_t state,
                                                                      const unsigned char* bytes,
                                                                      std::size_t size) {
  std::uint64_t wide = state;
  for (; size >= 8; bytes += 8, size -= 8) {
    std::uint64_t word;
    std::memcpy(&word, bytes, 8);
    wide = _mm_crc32_u64(wide, word);
  }
  auto narrow = static_cast<std::uint32_t>(wide);
  for (; size > 0; ++bytes, --size) narrow = _mm_crc32_u8(narrow, *bytes);
  return narrow;
}

bool has_crc_instruction() {
  static const bool supported = __builtin_cpu_supports("sse4.2");
  return supported;
}
#endif

}  // namespace

void Crc32c::update(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
#ifdef RL_CRC32C_HARDWARE
  if (has_crc_instruction()) {
    state_ = update_by_instruction(state_, bytes, size);
    return;
  }
#endif
  state_ = update_by_table(state_, bytes, size);
}

std::uint32_t crc32c(std::string_view data) {
  Crc32c crc;
  crc.update(data);
  return crc.value();
}

}  // namespace rl
