// Frame length, worst case (dynamic stuff bits after every 4 bits), as the Linux kernel's
// can_frame_bits() (include/linux/can/length.h, ISO 11898-1:2015 field names) counts it with
// the 3-bit intermission:
// - classic CAN, n data bytes: header 19 (11-bit ID) / 39 (29-bit) + 8·n + CRC field 16 bits,
//   stuffed L + (L − 1)/4, + 9 (ACK, EOF) + 3 = 55 + 10·n (11-bit) — also can-utils
//   canbusload's CFL_WORSTCASE figure; 80 + 10·n for a 29-bit ID as canbusload counts it.
// - CAN FD: header 22 (11-bit) / 41 (29-bit) + 8·n, stuffed L + (L − 1)/4, + CRC field 28
//   (n ≤ 16, CRC17 with stuff count and fixed stuff bits) / 33 (CRC21), + 9 + 3.
//   With the bit-rate switch (BRS) the part from ESI to the CRC delimiter runs at the data
//   bit rate: the arbitration bits SOF..BRS (17 / 36, stuffed) and ACK, EOF, intermission at
//   the nominal rate, the rest (stuffed ESI, DLC, data, CRC field) at the data rate.
#pragma once

#include <cstdint>

namespace gw::tools {

constexpr unsigned worst_case_frame_bits(unsigned data_bytes, bool extended_id) {
  return (extended_id ? 80U : 55U) + 10U * data_bytes;
}

struct FdFrameBits {
  unsigned nominal = 0;  // bits at the nominal (arbitration) rate
  unsigned data = 0;     // bits at the data rate (0 without BRS: all counted as nominal)
};

constexpr unsigned stuffed_bits(unsigned destuffed) { return destuffed + (destuffed - 1U) / 4U; }

constexpr FdFrameBits worst_case_fd_frame_bits(unsigned data_bytes, bool extended_id, bool brs) {
  const unsigned header = extended_id ? 41U : 22U;
  const unsigned arbitration = stuffed_bits(extended_id ? 36U : 17U);  // SOF .. BRS
  const unsigned crc_field = data_bytes <= 16U ? 28U : 33U;
  const unsigned stuffed = stuffed_bits(header + 8U * data_bytes);
  const unsigned tail = 9U + 3U;  // ACK slot, ACK delimiter, EOF, intermission
  if (!brs) return {stuffed + crc_field + tail, 0U};
  return {arbitration + tail, stuffed - arbitration + crc_field};
}

// The frame's bus time in nominal bit times (what a load percentage at the nominal rate counts).
constexpr double fd_frame_nominal_equivalent(const FdFrameBits& b, std::uint32_t bitrate, std::uint32_t data_bitrate) {
  return b.nominal + static_cast<double>(b.data) * bitrate / data_bitrate;
}

}  // namespace gw::tools
