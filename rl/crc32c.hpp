#pragma once
// CRC-32C (Castagnoli), the checksum TFRecord event files and checkpoint
// manifests carry. crc32c("123456789") == 0xE3069283. On x86-64 with SSE4.2
// the processor's crc32 instruction computes it (many GB/s, so checksumming a
// replay buffer of hundreds of megabytes costs a fraction of writing it);
// elsewhere a table does, with the same result.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace rl {

/// A running CRC-32C over data fed in pieces: the value after update(a),
/// update(b) equals crc32c(a + b).
class Crc32c {
 public:
  void update(const void* data, std::size_t size);
  void update(std::string_view data) { update(data.data(), data.size()); }
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xffffffffu;
};

std::uint32_t crc32c(std::string_view data);

}  // namespace rl
