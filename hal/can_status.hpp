// Result codes of the HAL, and the frame validity rules every backend applies.
#pragma once

#include <cstdint>

#include "hal/can_frame.hpp"

namespace gw::hal {

enum class Status : std::uint8_t {
  kOk,
  kTimeout,          // nothing received within the timeout (or nothing pending on a poll)
  kTxBufferFull,     // the transmit path is saturated; the frame was not sent
  kInvalidFrame,     // the frame breaks validate_frame()
  kInvalidArgument,  // e.g. too many filters
  kBusOff,
  kIoError,
  kClosed,
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kTimeout: return "timeout";
    case Status::kTxBufferFull: return "tx buffer full";
    case Status::kInvalidFrame: return "invalid frame";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kBusOff: return "bus off";
    case Status::kIoError: return "I/O error";
    case Status::kClosed: return "closed";
  }
  return "?";
}

enum class FrameError : std::uint8_t {
  kNone,
  kStandardIdTooLarge,  // > 0x7FF without the extended flag
  kExtendedIdTooLarge,  // > 0x1FFFFFFF
  kClassicLenTooLarge,  // > 8 (ISO 11898-1 classic CAN)
  kFdLenTooLarge,       // > 64
  kFdLenNotADlc,        // FD payloads are 0..8, 12, 16, 20, 24, 32, 48, 64 (ISO 11898-1:2015 §8.4.2.4)
  kFdRemoteFrame,       // CAN FD has no remote frames
  kUnknownFdFlags,      // only BRS (0x01) and ESI (0x02) exist
};

constexpr const char* to_string(FrameError e) {
  switch (e) {
    case FrameError::kNone: return "ok";
    case FrameError::kStandardIdTooLarge: return "standard id > 0x7FF";
    case FrameError::kExtendedIdTooLarge: return "extended id > 0x1FFFFFFF";
    case FrameError::kClassicLenTooLarge: return "classic CAN len > 8";
    case FrameError::kFdLenTooLarge: return "CAN FD len > 64";
    case FrameError::kFdLenNotADlc: return "CAN FD len is not a valid DLC length";
    case FrameError::kFdRemoteFrame: return "CAN FD frame cannot be RTR";
    case FrameError::kUnknownFdFlags: return "unknown CAN FD flags";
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
    if (f.id > 0x1FFFFFFFU) return FrameError::kExtendedIdTooLarge;
  } else if (f.id > 0x7FFU) {
    return FrameError::kStandardIdTooLarge;
  }
  if (f.fd) {
    if (f.len > CanFrame::kMaxFdLen) return FrameError::kFdLenTooLarge;
    if (!is_fd_length(f.len)) return FrameError::kFdLenNotADlc;
    if (f.rtr) return FrameError::kFdRemoteFrame;
    if ((f.fd_flags & ~(kCanFdBrs | kCanFdEsi)) != 0) return FrameError::kUnknownFdFlags;
  } else if (f.len > CanFrame::kMaxClassicLen) {
    return FrameError::kClassicLenTooLarge;
  }
  return FrameError::kNone;
}

}  // namespace gw::hal
