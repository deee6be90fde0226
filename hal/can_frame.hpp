// One CAN (or CAN FD) frame as the firmware and every bus backend see it. Plain data, the
// same layout on every platform; backends convert to/from their native form
// (struct can_frame / canfd_frame on SocketCAN).
#pragma once

#include <cstdint>

namespace gw::hal {

struct CanFrame {
  static constexpr std::uint8_t kMaxClassicLen = 8;
  static constexpr std::uint8_t kMaxFdLen = 64;

  std::uint32_t id = 0;       // 11-bit or 29-bit identifier, without flag bits
  std::uint8_t len = 0;       // payload bytes (DLC decoded), ≤ 8 classic, ≤ 64 FD
  bool extended = false;      // 29-bit identifier
  bool rtr = false;           // remote transmission request (classic only)
  bool fd = false;            // CAN FD frame
  std::uint8_t fd_flags = 0;  // CANFD_BRS (0x01), CANFD_ESI (0x02) as in linux/can.h
  std::uint8_t data[kMaxFdLen] = {};
};

}  // namespace gw::hal
