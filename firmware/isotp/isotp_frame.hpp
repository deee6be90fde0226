// Building the CAN frame that carries one N_PDU, with optional padding.
#pragma once

#include <cstdint>
#include <cstring>

#include "firmware/isotp/isotp_config.hpp"
#include "firmware/isotp/isotp_pci.hpp"
#include "hal/can_frame.hpp"

namespace gw::fw::isotp {

// pdu[0..n) is PCI + data; without padding CAN_DL = n (can-isotp's default), with padding 8.
inline hal::CanFrame make_frame(const Config& cfg, const std::uint8_t* pdu, std::uint8_t n) {
  hal::CanFrame f;
  f.id = cfg.tx_id;
  f.extended = cfg.extended_ids;
  std::memcpy(f.data, pdu, n);
  if (cfg.padding) {
    for (std::uint8_t i = n; i < kCanDl; ++i) f.data[i] = cfg.pad_byte;
    f.len = kCanDl;
  } else {
    f.len = n;
  }
  return f;
}

}  // namespace gw::fw::isotp
