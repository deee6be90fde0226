// Result codes of the HAL, and the frame validity rules every backend applies.
#pragma once

#include <cstdint>

#include "hal/can_frame.hpp"

namespace gw::hal {

enum class Status : std::uint8_t {
  ok,
  timeout,          // nothing received within the timeout (or nothing pending on a poll)
  tx_buffer_full,     // the transmit path is saturated; the frame was not sent
  invalid_frame,     // the frame breaks validate_frame()
  invalid_argument,  // e.g. too many filters
  bus_off,
  io_error,
  closed,
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::timeout: return "timeout";
    case Status::tx_buffer_full: return "tx buffer full";
    case Status::invalid_frame: return "invalid frame";
    case Status::invalid_argument: return "invalid argument";
    case Status::bus_off: return "bus off";
    case Status::io_error: return "I/O error";
    case Status::closed: return "closed";
  }
  return "?";
}

enum class FrameError : std::uint8_t {
  none,
  standard_id_too_large,  // > 0x7FF without the extended flag
  extended_id_too_large,  // > 0x1FFFFFFF
  classic_len_too_large,  // > 8 (ISO 11898-1 classic CAN)
  fd_len_too_large,       // > 64
  fd_len_not_a_dlc,        // FD payloads are 0..8, 12, 16, 20, 24, 32, 48, 64 (ISO 11898-1:2015 §8.4.2.4)
  fd_remote_frame,       // CAN FD has no remote frames
  unknown_fd_flags,      // only BRS (0x01) and ESI (0x02) exist
};

constexpr const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::none: return "ok";
    case FrameError::standard_id_too_large: return "standard id > 0x7FF";
    case FrameError::extended_id_too_large: return "extended id > 0x1FFFFFFF";
    case FrameError::classic_len_too_large: return "classic CAN len > 8";
    case FrameError::fd_len_too_large: return "CAN FD len > 64";
    case FrameError::fd_len_not_a_dlc: return "CAN FD len is not a valid DLC length";
    case FrameError::fd_remote_frame: return "CAN FD frame cannot be RTR";
    case FrameError::unknown_fd_flags: return "unknown CAN FD flags";
  }
  return "?";
}

inline constexpr std::uint8_t kCanFdBrs = 0x01;  // linux/can.h CANFD_BRS
inline constexpr std::uint8_t kCanFdEsi = 0x02;  // linux/can.h CANFD_ESI

constexpr bool is_fd_length(std::uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}

constexpr FrameError validate_frame(const CanFrame& f) {
  if (f.extended) {
    if (f.id > 0x1FFFFFFFU) return FrameError::extended_id_too_large;
  } else if (f.id > 0x7FFU) {
    return FrameError::standard_id_too_large;
  }
  if (f.fd) {
    if (f.len > CanFrame::kMaxFdLen) return FrameError::fd_len_too_large;
    if (!is_fd_length(f.len)) return FrameError::fd_len_not_a_dlc;
    if (f.rtr) return FrameError::fd_remote_frame;
    if ((f.fd_flags & ~(kCanFdBrs | kCanFdEsi)) != 0) return FrameError::unknown_fd_flags;
  } else if (f.len > CanFrame::kMaxClassicLen) {
    return FrameError::classic_len_too_large;
  }
  return FrameError::none;
}

}  // namespace gw::hal
