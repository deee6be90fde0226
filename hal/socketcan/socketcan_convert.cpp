#include "hal/socketcan/socketcan_convert.hpp"

#include <linux/can/error.h>

#include <cstring>

namespace gw::hal::socketcan {
namespace {

canid_t kernel_id(const CanFrame& f) {
  return f.extended ? (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG : f.id & CAN_SFF_MASK;
}

void decode_id(canid_t id, CanFrame& f) {
  f.extended = (id & CAN_EFF_FLAG) != 0;
  f.id = f.extended ? id & CAN_EFF_MASK : id & CAN_SFF_MASK;
}

}  // namespace

can_frame to_can_frame(const CanFrame& f) {
  can_frame k{};
  k.can_id = kernel_id(f) | (f.rtr ? CAN_RTR_FLAG : 0U);
  k.can_dlc = f.len;  // == len for classic CAN (len8_dlc not used)
  if (!f.rtr) std::memcpy(k.data, f.data, f.len);
  return k;
}

canfd_frame to_canfd_frame(const CanFrame& f) {
  canfd_frame k{};
  k.can_id = kernel_id(f);
  k.len = f.len;
  k.flags = static_cast<__u8>(f.fd_flags | CANFD_FDF);
  std::memcpy(k.data, f.data, f.len);
  return k;
}

bool is_error_frame(canid_t can_id) { return (can_id & CAN_ERR_FLAG) != 0; }

bool from_can_frame(const can_frame& k, CanFrame& f, const char** reason) {
  if (is_error_frame(k.can_id)) {
    *reason = "error frame";
    return false;
  }
  if (k.can_dlc > CAN_MAX_DLEN) {
    *reason = "classic CAN len > 8";
    return false;
  }
  f = CanFrame{};
  decode_id(k.can_id, f);
  f.rtr = (k.can_id & CAN_RTR_FLAG) != 0;
  f.len = k.can_dlc;
  if (!f.rtr) std::memcpy(f.data, k.data, f.len);
  return true;
}

bool from_canfd_frame(const canfd_frame& k, CanFrame& f, const char** reason) {
  if (is_error_frame(k.can_id)) {
    *reason = "error frame";
    return false;
  }
  if (k.len > CANFD_MAX_DLEN) {
    *reason = "CAN FD len > 64";
    return false;
  }
  f = CanFrame{};
  decode_id(k.can_id, f);
  f.fd = true;
  f.fd_flags = static_cast<std::uint8_t>(k.flags & (CANFD_BRS | CANFD_ESI));
  f.len = k.len;
  std::memcpy(f.data, k.data, f.len);
  return true;
}

void apply_error_frame(const can_frame& k, CanErrorState& s) {
  const canid_t cls = k.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_BUSOFF) != 0) s.level = ErrorLevel::bus_off;
  if ((cls & CAN_ERR_RESTARTED) != 0) s.level = ErrorLevel::error_active;
  if ((cls & CAN_ERR_TX_TIMEOUT) != 0) ++s.tx_errors;
  if ((cls & CAN_ERR_CRTL) != 0) {
    const __u8 c = k.data[1];
    if ((c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0) ++s.rx_overruns;
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      s.level = ErrorLevel::error_passive;
    } else if ((c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      s.level = ErrorLevel::error_warning;
    } else if (c == CAN_ERR_CRTL_ACTIVE) {
      s.level = ErrorLevel::error_active;
    }
  }
  if ((cls & CAN_ERR_CNT) != 0) {  // counters valid (linux/can/error.h, since 5.19)
    s.tx_error_counter = k.data[6];
    s.rx_error_counter = k.data[7];
  }
}

}  // namespace gw::hal::socketcan
