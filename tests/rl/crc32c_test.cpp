#include "rl/crc32c.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace rl {
namespace {

// CRC-32C one bit at a time, straight from its definition (reflected
// polynomial 0x82F63B78): the reference for the fast paths.
std::uint32_t crc32c_bit_by_bit(const std::string& data) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char byte : data) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1) ? (crc >> 1) ^ 0x82f63b78u : crc >> 1;
  }
  return ~crc;
}

TEST(Crc32c_Unit, KnownVectors) {
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c(""), 0u);
  EXPECT_EQ(crc32c(std::string(32, '\0')), 0x8A9136AAu);  // RFC 3720, B.4
  EXPECT_EQ(crc32c(std::string(32, '\xff')), 0x62A8AB43u);
}

TEST(Crc32c_Unit, EqualsTheDefinitionAtEveryLengthAndOffset) {
  std::mt19937 random(7);
  std::string data(300, '\0');
  for (auto& byte : data) byte = static_cast<char>(random());
  for (std::size_t begin = 0; begin < 9; ++begin) {
    for (std::size_t length = 0; begin + length <= data.size(); length += 13) {
      const auto part = data.substr(begin, length);
      ASSERT_EQ(crc32c(part), crc32c_bit_by_bit(part)) << begin << " " << length;
    }
  }
}

TEST(Crc32c_Unit, PiecesGiveTheChecksumOfTheWhole) {
  const std::string data = "a checkpoint's bytes, fed to the checksum in uneven pieces";
  Crc32c running;
  for (std::size_t at = 0, piece = 1; at < data.size(); at += piece, piece = piece * 2 + 1) {
    running.update(std::string_view(data).substr(at, piece));
  }
  EXPECT_EQ(running.value(), crc32c(data));
}

}  // namespace
}  // namespace rl
