#include "sim_host/bus_run/bus_transport.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

namespace gw::sim {

namespace {

// [bus] plan_transfer = "fd" on SocketCAN: every interface must carry CAN FD frames (MTU 72,
// CANFD_MTU: `ip link set vcanN mtu 72`); empty string when it does.
std::string socketcan_fd_missing(const std::string& ifname) {
  std::ifstream in(fmt::format("/sys/class/net/{}/mtu", ifname));
  long mtu = 0;
  if (!(in >> mtu)) return fmt::format("{}: no such network interface (cannot read its MTU)", ifname);
  if (mtu != 72)
    return fmt::format("the scenario's [bus] plan_transfer = \"fd\" needs CAN FD interfaces, but {} has MTU {} "
                       "(classic CAN); make it FD-capable with `ip link set {} mtu 72`, or use plan_transfer = \"classic\"",
                       ifname, mtu, ifname);
  return {};
}

std::string probe_socketcan() {
  const int fd = ::socket(AF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd >= 0) {
    ::close(fd);
    return {};
  }
  return fmt::format(
      "SocketCAN is not available on this kernel: socket(AF_CAN, SOCK_RAW, CAN_RAW) failed: {} "
      "(the kernel lacks CONFIG_CAN / the can-raw module); use --bus ubus, the user-space bus",
      std::strerror(errno));
}

BusTransport refused(BusTransport t, int code, std::string msg) {
  t.exit_code = code;
  t.error = std::move(msg);
  return t;
}

}  // namespace

BusTransport parse_bus_transport(const std::string& bus, bool attach, bool plan_fd, int vehicles) {
  BusTransport t;
  t.scheme = bus;
  if (const auto c = bus.find(':'); c != std::string::npos) {
    t.scheme = bus.substr(0, c);
    t.prefix = bus.substr(c + 1);
  }
  if (t.scheme != "ubus" && t.scheme != "inproc" && t.scheme != "socketcan")
    return refused(t, 2, fmt::format("unknown bus '{}' (expected ubus, inproc or socketcan:<prefix>)", bus));
  if (t.scheme == "socketcan") {
    if (t.prefix.empty()) return refused(t, 2, "--bus socketcan:<prefix> needs an interface prefix (e.g. socketcan:vcan)");
    if (auto e = probe_socketcan(); !e.empty()) return refused(t, 1, e);
    if (plan_fd)
      for (int k = 1; k <= vehicles; ++k)
        if (auto e = socketcan_fd_missing(fmt::format("{}{}", t.prefix, k)); !e.empty()) return refused(t, 2, e);
  }
  if (t.scheme == "inproc" && attach) return refused(t, 2, "--attach needs a shared bus (ubus or socketcan)");
  if (t.scheme == "inproc" && !t.prefix.empty()) return refused(t, 2, fmt::format("--bus {}: inproc takes no name", bus));
  return t;
}

long socketcan_receivers(const std::string& ifname) {
  long count = 0;
  bool any = false;
  for (const char* list : {"all", "fil", "inv", "sff", "eff", "err"}) {
    std::ifstream in(fmt::format("/proc/net/can/rcvlist_{}", list));
    if (!in) continue;
    any = true;
    std::string tok;
    while (in >> tok) count += tok == ifname ? 1 : 0;
  }
  return any ? count : -1;
}

}  // namespace gw::sim
