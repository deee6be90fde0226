// socketcan:<ifname> — raw SocketCAN (PF_CAN, SOCK_RAW, CAN_RAW) on vcan or real CAN.
// Filters go to the kernel (CAN_RAW_FILTER), receive-own to CAN_RAW_RECV_OWN_MSGS, CAN FD
// is enabled (CAN_RAW_FD_FRAMES) when the interface's MTU allows it, error frames are
// subscribed (CAN_RAW_ERR_FILTER) and folded into error_state(), kernel drops are read
// from SO_RXQ_OVFL. Receive with a timeout is poll().
#pragma once

#include <memory>
#include <string>

#include "hal/can_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_socketcan_port(const std::string& ifname, std::string& error);

}  // namespace gw::hal
