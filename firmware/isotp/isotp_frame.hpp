// Building the CAN frame that carries one N_PDU, with optional padding.
#pragma once

#include <cstdint>
#include <cstring>

#include "firmware/isotp/isotp_config.hpp"
#include "firmware/isotp/isotp_pci.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_status.hpp"

namespace gw::fw::isotp {

// pdu[0..n) is PCI + data (n ≤ TX_DL). CAN_DL: n ≤ 8 gives n (can-isotp's default) or 8 with
// padding; n > 8 (CAN FD only) the next CAN FD data length, padded with pad_byte (§10.4.2.2).
inline hal::CanFrame make_frame(const Config& cfg, const std::uint8_t* pdu, std::uint8_t n) {
  hal::CanFrame f;
  f.id = cfg.tx_id;
  f.extended = cfg.extended_ids;
  f.fd = cfg.fd;
  f.fd_flags = cfg.fd && cfg.brs ? hal::kCanFdBrs : std::uint8_t{0};
  std::memcpy(f.data, pdu, n);
  std::uint8_t len = n;
  if (n > kCanDl) {
    len = fd_frame_len(n);
  } else if (cfg.padding) {
    len = kCanDl;
  }
  for (std::uint8_t i = n; i < len; ++i) f.data[i] = cfg.pad_byte;
  f.len = len;
  return f;
}

}  // namespace gw::fw::isotp
