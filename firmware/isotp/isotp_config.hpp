// Configuration and result codes shared by the ISO-TP sender and receiver.
#pragma once

#include <cstdint>

#include "firmware/isotp/isotp_pci.hpp"

namespace gw::fw::isotp {

struct Config {
  std::uint32_t tx_id = 0;  // frames we send (SF/FF/CF, and our FC)
  std::uint32_t rx_id = 0;  // frames we accept
  bool extended_ids = false;
  // Link layer: classic CAN (fd false, TX_DL 8) or CAN FD frames (fd true) with TX_DL one of
  // 8, 12, 16, 20, 24, 32, 48, 64 (ISO 15765-2:2016 §9.6, the FF and every CF but the last
  // fill TX_DL); brs: CAN FD frames are sent with the bit-rate switch. The receiver takes
  // classic and CAN FD frames alike and uses the RX_DL the FF brings (read_ff_pci).
  bool fd = false;
  std::uint8_t tx_dl = 8;
  bool brs = true;
  // Padding to CAN_DL 8 (ISO 15765-2 §10.4.2.1). Off matches can-isotp/isotpsend defaults
  // (minimal CAN_DL); 0xCC is the customary pad byte (0xAA also common). A CAN FD frame with
  // more than 8 PDU bytes is always padded with pad_byte up to the next CAN FD data length
  // (§10.4.2.2), as the frame format has no other lengths.
  bool padding = false;
  std::uint8_t pad_byte = 0xCC;
  // What our receiver announces in its FC: BS (0 = no further FC) and STmin (encoded).
  std::uint8_t block_size = 0;
  std::uint8_t st_min_raw = 0;
  // Timeouts (§9.8.2, Table 16: 1000 ms each). N_As bounds a send the port keeps refusing.
  std::uint32_t n_as_us = 1'000'000;
  std::uint32_t n_bs_us = 1'000'000;
  std::uint32_t n_cr_us = 1'000'000;
  // Sender: FC.WAIT frames tolerated in a row (N_WFTmax). Receiver: WAITs it sends while its
  // buffer still holds an unreleased message, one every wait_interval_us (< the peer's N_Bs).
  std::uint8_t wft_max = 8;
  std::uint32_t wait_interval_us = 250'000;
  // Bounded work: at most this many CAN frames per poll() call.
  std::uint16_t max_frames_per_poll = 16;
};

// Why a configuration cannot be used, or nullptr when it can.
constexpr const char* config_error(const Config& c) {
  if (!valid_tx_dl(c.tx_dl)) return "TX_DL must be 8, 12, 16, 20, 24, 32, 48 or 64";
  if (c.tx_dl > kCanDl && !c.fd) return "TX_DL above 8 needs CAN FD frames";
  return nullptr;
}

// N_Result of ISO 15765-2 §8.3.7.
enum class Result : std::uint8_t {
  in_progress,
  ok,
  timeout_a,      // N_TIMEOUT_A
  timeout_bs,     // N_TIMEOUT_Bs
  timeout_cr,     // N_TIMEOUT_Cr
  wrong_sn,       // N_WRONG_SN
  invalid_fs,     // N_INVALID_FS
  unexpected_pdu, // N_UNEXP_PDU
  wft_overrun,    // N_WFT_OVRN
  buffer_overflow,// N_BUFFER_OVFLW
  error,         // N_ERROR (e.g. nothing to send)
};

constexpr const char* to_string(Result r) {
  switch (r) {
    case Result::in_progress: return "in progress";
    case Result::ok: return "N_OK";
    case Result::timeout_a: return "N_TIMEOUT_A";
    case Result::timeout_bs: return "N_TIMEOUT_Bs";
    case Result::timeout_cr: return "N_TIMEOUT_Cr";
    case Result::wrong_sn: return "N_WRONG_SN";
    case Result::invalid_fs: return "N_INVALID_FS";
    case Result::unexpected_pdu: return "N_UNEXP_PDU";
    case Result::wft_overrun: return "N_WFT_OVRN";
    case Result::buffer_overflow: return "N_BUFFER_OVFLW";
    case Result::error: return "N_ERROR";
  }
  return "?";
}

}  // namespace gw::fw::isotp
