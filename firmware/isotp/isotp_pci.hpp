// ISO 15765-2:2016 protocol control information (PCI) for normal addressing on classic CAN
// (8-byte frames): the pure encode/decode half of ISO-TP, no state, no time.
//   SF  §9.6.2  byte0 = 0x0L (SF_DL 1..7)
//   FF  §9.6.3  byte0 = 0x1H, byte1 = L (FF_DL 8..4095); escape: 0x10 0x00 + FF_DL as 32-bit
//               big-endian (FF_DL > 4095), which Linux can-isotp also speaks
//   CF  §9.6.4  byte0 = 0x2N (SN 0..15, the first CF after the FF has SN 1)
//   FC  §9.6.5  byte0 = 0x3S (FS 0 CTS, 1 WAIT, 2 OVFLW), byte1 = BS, byte2 = STmin
#pragma once

#include <cstdint>

namespace gw::fw::isotp {

inline constexpr std::uint8_t kCanDl = 8;          // classic CAN frame carrying ISO-TP
inline constexpr std::uint8_t kSfMaxData = 7;      // 8 − 1 PCI byte
inline constexpr std::uint8_t kFfData = 6;         // 8 − 2 PCI bytes
inline constexpr std::uint8_t kFfEscapeData = 2;   // 8 − 6 PCI bytes
inline constexpr std::uint8_t kCfData = 7;
inline constexpr std::uint32_t kFfDlMax12Bit = 4095;

enum class PciType : std::uint8_t { kSingle = 0, kFirst = 1, kConsecutive = 2, kFlowControl = 3, kInvalid = 0xF };
enum class FlowStatus : std::uint8_t { kContinueToSend = 0, kWait = 1, kOverflow = 2 };

constexpr PciType pci_type(std::uint8_t byte0) {
  const auto t = static_cast<std::uint8_t>(byte0 >> 4);
  return t <= 3 ? static_cast<PciType>(t) : PciType::kInvalid;
}

// STmin (§9.6.5.4, Table 20): 0x00–0x7F = 0–127 ms, 0xF1–0xF9 = 100–900 µs. Reserved values
// must be treated as 0x7F (127 ms) by the sender.
constexpr std::uint32_t st_min_to_us(std::uint8_t raw) {
  if (raw <= 0x7F) return std::uint32_t{raw} * 1000U;
  if (raw >= 0xF1 && raw <= 0xF9) return std::uint32_t{static_cast<std::uint8_t>(raw - 0xF0)} * 100U;
  return 127'000U;
}

// The smallest encodable STmin that is >= us (so a receiver never gets frames too fast).
constexpr std::uint8_t st_min_from_us(std::uint32_t us) {
  if (us == 0) return 0;
  if (us <= 900) return static_cast<std::uint8_t>(0xF0 + (us + 99U) / 100U);
  const std::uint32_t ms = (us + 999U) / 1000U;
  return static_cast<std::uint8_t>(ms > 127U ? 127U : ms);
}

// Writes the FF PCI for ff_dl into out[0..]; returns the PCI length (2, or 6 with escape).
constexpr std::uint8_t write_ff_pci(std::uint32_t ff_dl, std::uint8_t* out) {
  if (ff_dl <= kFfDlMax12Bit) {
    out[0] = static_cast<std::uint8_t>(0x10U | (ff_dl >> 8));
    out[1] = static_cast<std::uint8_t>(ff_dl & 0xFFU);
    return 2;
  }
  out[0] = 0x10;
  out[1] = 0x00;
  out[2] = static_cast<std::uint8_t>(ff_dl >> 24);
  out[3] = static_cast<std::uint8_t>(ff_dl >> 16);
  out[4] = static_cast<std::uint8_t>(ff_dl >> 8);
  out[5] = static_cast<std::uint8_t>(ff_dl);
  return 6;
}

struct FirstFrameInfo {
  bool valid = false;
  std::uint32_t ff_dl = 0;
  std::uint8_t data_offset = 0;  // 2, or 6 with escape
};

// Accepts only what §9.6.3 allows on classic CAN: CAN_DL 8, FF_DL >= 8 in the 12-bit form,
// FF_DL > 4095 in the escape form.
constexpr FirstFrameInfo read_ff_pci(const std::uint8_t* d, std::uint8_t len) {
  FirstFrameInfo info;
  if (len != kCanDl || pci_type(d[0]) != PciType::kFirst) return info;
  const std::uint32_t dl12 = (std::uint32_t{static_cast<std::uint8_t>(d[0] & 0x0F)} << 8) | d[1];
  if (dl12 != 0) {
    info.valid = dl12 > kSfMaxData;
    info.ff_dl = dl12;
    info.data_offset = 2;
    return info;
  }
  const std::uint32_t dl32 = (std::uint32_t{d[2]} << 24) | (std::uint32_t{d[3]} << 16) | (std::uint32_t{d[4]} << 8) | d[5];
  info.valid = dl32 > kFfDlMax12Bit;
  info.ff_dl = dl32;
  info.data_offset = 6;
  return info;
}

}  // namespace gw::fw::isotp
