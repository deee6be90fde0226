// CRC-32 as in IEEE 802.3 / ISO-HDLC (the "CRC-32" of zlib and PNG): reflected polynomial
// 0x04C11DB7 (0xEDB88320 reversed), init 0xFFFFFFFF, final XOR 0xFFFFFFFF.
// Check value (Greg Cook's CRC catalogue, CRC-32/ISO-HDLC): crc32("123456789") = 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw {

inline constexpr std::uint32_t kCrc32Check = 0xCBF43926U;

std::uint32_t crc32(const std::uint8_t* data, std::size_t length);

}  // namespace gw::fw
