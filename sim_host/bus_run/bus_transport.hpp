// The transport a bus run uses (--bus ubus[:NAME] | inproc | socketcan:<prefix>): the URI
// split into scheme and name, checked against the run before anything is opened, and what
// the host can learn about the SocketCAN interfaces from the kernel.
#pragma once

#include <string>

namespace gw::sim {

struct BusTransport {
  std::string scheme;  // ubus, inproc or socketcan
  std::string prefix;  // after the ':' ("" without one): the ubus namespace or the interface prefix
  int exit_code = 0;   // 0 usable; 1 the kernel cannot provide it; 2 bad input
  std::string error;   // "" when usable
};

// --bus parsed and checked for this run: the scheme is known, socketcan has a prefix, the
// kernel has SocketCAN and, with plan_fd, FD-capable interfaces <prefix>1..<prefix>N;
// inproc is neither attached nor named.
BusTransport parse_bus_transport(const std::string& bus, bool attach, bool plan_fd, int vehicles);

// Receivers registered on a SocketCAN interface (raw and can-isotp sockets), from the
// kernel's receive lists /proc/net/can/rcvlist_{all,fil,inv,sff,eff,err}; -1 if unreadable.
long socketcan_receivers(const std::string& ifname);

}  // namespace gw::sim
