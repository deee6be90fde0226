// CRC-8 SAE J1850 (polynomial 0x1D, MSB first, no reflection), as used by AUTOSAR E2E
// profile 1/11. Two parameter sets matter:
//   - greenwave / E2E profile 1: init 0x00, no final XOR. Check value of "123456789" = 0x37
//     (docs/spec.md §3.4). E2E profile 1 specifies the CRC with start value 0x00 and no final XOR (it
//     calls the AUTOSAR Crc library with 0x00 ^ 0xFF and undoes the library's final XOR).
//   - AUTOSAR Crc_CalculateCRC8 / SAE J1850 proper: init 0xFF, final XOR 0xFF, check 0x4B.
// greenwave's E2E uses the first; the second is provided for tools and is tested too.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace gw::fw {

inline constexpr std::uint8_t kCrc8J1850Poly = 0x1D;

namespace detail {
constexpr std::array<std::uint8_t, 256> make_crc8_table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < 256U; ++i) {
    unsigned crc = i;
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x80U) != 0U ? ((crc << 1U) ^ kCrc8J1850Poly) : (crc << 1U);
    }
    table[i] = static_cast<std::uint8_t>(crc & 0xFFU);
  }
  return table;
}
inline constexpr std::array<std::uint8_t, 256> kCrc8Table = make_crc8_table();
}  // namespace detail

// Continues a CRC over `len` bytes starting from `crc` (no final XOR applied).
constexpr std::uint8_t crc8_sae_j1850_update(std::uint8_t crc, const std::uint8_t* data, std::size_t len) {
  for (std::size_t i = 0; i < len; ++i) {
    crc = detail::kCrc8Table[static_cast<std::uint8_t>(crc ^ data[i])];
  }
  return crc;
}

// Profile 1 parameters: init 0x00, no final XOR ("123456789" -> 0x37).
constexpr std::uint8_t crc8_sae_j1850_zero(const std::uint8_t* data, std::size_t len) {
  return crc8_sae_j1850_update(0x00, data, len);
}

// SAE J1850 / AUTOSAR Crc_CalculateCRC8 parameters: init 0xFF, final XOR 0xFF ("123456789" -> 0x4B).
constexpr std::uint8_t crc8_sae_j1850_autosar(const std::uint8_t* data, std::size_t len) {
  return static_cast<std::uint8_t>(crc8_sae_j1850_update(0xFF, data, len) ^ 0xFFU);
}

}  // namespace gw::fw
