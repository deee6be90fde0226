// ISO 15765-2:2016 protocol control information (PCI) for normal addressing, on classic CAN
// (TX_DL 8) and CAN FD (TX_DL 8, 12, 16, 20, 24, 32, 48 or 64): the pure encode/decode half of
// ISO-TP, no state, no time.
//   SF  §9.6.2  CAN_DL ≤ 8: byte0 = 0x0L (SF_DL 1..7 in the low nibble);
//               CAN_DL > 8 (CAN FD only): escape, byte0 = 0x00, byte1 = SF_DL (1..CAN_DL−2)
//   FF  §9.6.3  byte0 = 0x1H, byte1 = L (FF_DL FF_DLmin..4095); escape: 0x10 0x00 + FF_DL as
//               32-bit big-endian (FF_DL > 4095), which Linux can-isotp also speaks. The FF
//               fills TX_DL; its CAN_DL is the RX_DL the receiver uses for the CFs.
//   CF  §9.6.4  byte0 = 0x2N (SN 0..15, the first CF after the FF has SN 1); every CF but
//               the last fills TX_DL
//   FC  §9.6.5  byte0 = 0x3S (FS 0 CTS, 1 WAIT, 2 OVFLW), byte1 = BS, byte2 = STmin
#pragma once

#include <cstdint>

namespace gw::fw::isotp {

inline constexpr std::uint8_t kCanDl = 8;          // classic CAN frame carrying ISO-TP
inline constexpr std::uint8_t kMaxTxDl = 64;       // the largest CAN FD frame
inline constexpr std::uint8_t kSfMaxData = 7;      // CAN_DL ≤ 8: 8 − 1 PCI byte
inline constexpr std::uint8_t kFfData = 6;         // TX_DL 8: 8 − 2 PCI bytes
inline constexpr std::uint8_t kFfEscapeData = 2;   // TX_DL 8: 8 − 6 PCI bytes
inline constexpr std::uint8_t kCfData = 7;         // TX_DL 8: 8 − 1 PCI byte
inline constexpr std::uint32_t kFfDlMax12Bit = 4095;

enum class PciType : std::uint8_t { single = 0, first = 1, consecutive = 2, flow_control = 3, invalid = 0xF };
enum class FlowStatus : std::uint8_t { continue_to_send = 0, wait = 1, overflow = 2 };

constexpr PciType pci_type(std::uint8_t byte0) {
  const auto t = static_cast<std::uint8_t>(byte0 >> 4);
  return t <= 3 ? static_cast<PciType>(t) : PciType::invalid;
}

// TX_DL (the link-layer data length the sender uses): 8 on classic CAN; on CAN FD any CAN FD data
// length from 8 up (ISO 11898-1:2015 DLC 8..15 → 8, 12, 16, 20, 24, 32, 48, 64).
constexpr bool valid_tx_dl(std::uint8_t dl) {
  return dl == 8 || dl == 12 || dl == 16 || dl == 20 || dl == 24 || dl == 32 || dl == 48 || dl == 64;
}

// The smallest CAN FD data length ≥ n (n ≤ 64): what a frame of n PDU bytes is padded to
// (ISO 11898-1:2015 Table 5 DLC lengths; ISO 15765-2:2016 §10.4.2.2 CAN FD padding).
constexpr std::uint8_t fd_frame_len(std::uint8_t n) {
  if (n <= 8) return n;
  if (n <= 12) return 12;
  if (n <= 16) return 16;
  if (n <= 20) return 20;
  if (n <= 24) return 24;
  if (n <= 32) return 32;
  if (n <= 48) return 48;
  return 64;
}

// The most data one SF carries at TX_DL: 7 with the 4-bit SF_DL, TX_DL − 2 with the escape.
constexpr std::uint8_t sf_max_data(std::uint8_t tx_dl) {
  return tx_dl <= kCanDl ? kSfMaxData : static_cast<std::uint8_t>(tx_dl - 2U);
}
// Data bytes of an FF (12-bit or escape FF_DL) and of a full CF at TX_DL.
constexpr std::uint8_t ff_data(std::uint8_t tx_dl, std::uint32_t ff_dl) {
  return static_cast<std::uint8_t>(tx_dl - (ff_dl <= kFfDlMax12Bit ? 2U : 6U));
}
constexpr std::uint8_t cf_data(std::uint8_t tx_dl) { return static_cast<std::uint8_t>(tx_dl - 1U); }
// FF_DLmin (§9.6.3.2): the smallest FF_DL that does not fit an SF at this RX_DL — 8 for
// RX_DL 8, RX_DL − 1 above (an escape SF carries up to RX_DL − 2 bytes).
constexpr std::uint32_t ff_dl_min(std::uint8_t rx_dl) {
  return rx_dl <= kCanDl ? kCanDl : std::uint32_t{rx_dl} - 1U;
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

// Writes the SF PCI for sf_dl into out[0..]; returns the PCI length: 1 when the SF fits a
// CAN_DL ≤ 8 frame (sf_dl ≤ 7), else 2 (the escape, only valid on CAN FD with CAN_DL > 8).
constexpr std::uint8_t write_sf_pci(std::uint8_t sf_dl, std::uint8_t* out) {
  if (sf_dl <= kSfMaxData) {
    out[0] = sf_dl;
    return 1;
  }
  out[0] = 0x00;
  out[1] = sf_dl;
  return 2;
}

// Writes the FC PCI (§9.6.5: byte0 = 0x3S with FlowStatus S, byte1 = BS, byte2 = STmin in its
// raw §9.6.5.4 encoding) into out[0..3); returns the PCI length, 3.
constexpr std::uint8_t write_fc_pci(FlowStatus fs, std::uint8_t block_size, std::uint8_t st_min_raw, std::uint8_t* out) {
  out[0] = static_cast<std::uint8_t>((static_cast<std::uint8_t>(PciType::flow_control) << 4) | static_cast<std::uint8_t>(fs));
  out[1] = block_size;
  out[2] = st_min_raw;
  return 3;
}

struct SingleFrameInfo {
  bool valid = false;
  std::uint8_t sf_dl = 0;
  std::uint8_t data_offset = 0;  // 1, or 2 with escape
};

// §9.6.2.2: with CAN_DL ≤ 8 the low nibble is SF_DL (1..7, carried by the frame; 0 is
// invalid there); with CAN_DL > 8 the nibble must be 0 and byte1 holds SF_DL (1..CAN_DL−2).
constexpr SingleFrameInfo read_sf_pci(const std::uint8_t* d, std::uint8_t len) {
  SingleFrameInfo info;
  if (len == 0 || pci_type(d[0]) != PciType::single) return info;
  const auto nibble = static_cast<std::uint8_t>(d[0] & 0x0F);
  if (len <= kCanDl) {
    info.valid = nibble != 0 && nibble <= kSfMaxData && nibble + 1U <= len;
    info.sf_dl = nibble;
    info.data_offset = 1;
    return info;
  }
  info.valid = nibble == 0 && d[1] != 0 && d[1] + 2U <= len;
  info.sf_dl = d[1];
  info.data_offset = 2;
  return info;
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
  std::uint8_t rx_dl = 0;        // the FF's CAN_DL: the sender's TX_DL (§9.6.3.2)
};

// Accepts only what §9.6.3 allows: CAN_DL a valid TX_DL (8 on classic CAN, 8..64 on CAN FD),
// which becomes RX_DL; FF_DL ≥ FF_DLmin(RX_DL) in the 12-bit form, FF_DL > 4095 in the
// escape form.
constexpr FirstFrameInfo read_ff_pci(const std::uint8_t* d, std::uint8_t len) {
  FirstFrameInfo info;
  if (!valid_tx_dl(len) || pci_type(d[0]) != PciType::first) return info;
  info.rx_dl = len;
  const std::uint32_t dl12 = (std::uint32_t{static_cast<std::uint8_t>(d[0] & 0x0F)} << 8) | d[1];
  if (dl12 != 0) {
    info.valid = dl12 >= ff_dl_min(len);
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
