// Opens a CAN port from a bus URI, so the transport is a run-time choice:
//   socketcan:<ifname>   raw SocketCAN (vcan0, can0)
//   ubus:<channel>       user-space bus over shared memory (embedded default, multi-process)
//   inproc:<channel>     in-process bus for tests
//   slcan:<path>         SLCAN (Lawicel serial-line CAN) on a tty, pty or UNIX socket, as the
//                        PC side (the initiator: C, S<n>, O at open, C at close; hal/slcan/)
// (ubus and inproc take ?wake=<group>, slcan ?baud=<n>&bitrate=<n>: bus_uri.hpp)
// Returns nullptr and a message naming the URI on failure.
#pragma once

#include <memory>
#include <string>

#include "hal/can_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_can_port(const std::string& uri, std::string& error);

}  // namespace gw::hal
