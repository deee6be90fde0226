// The bus URI grammar, parsed without opening anything:
//   socketcan:<ifname>   a Linux interface name: 1..15 bytes (IFNAMSIZ − 1), no '/', no
//                        whitespace, not "." or ".." (the kernel's dev_valid_name rules)
//   ubus:<channel>       [A-Za-z0-9_.-]{1,64}, not "." or ".." (a file name under the ubus dir)
//   inproc:<channel>     any non-empty name without '?'
//   slcan:<path>         SLCAN (Lawicel serial-line CAN, hal/slcan/) on the tty, pty,
//                        character device or UNIX socket at <path>: 1..4096 bytes, no '?',
//                        no whitespace or control characters (the path is a candump log's
//                        interface column)
// The ring buses (ubus, inproc) take one option:
//   <scheme>:<channel>?wake=<group>   the port joins wake group <group> (the ubus channel-name
//                        rule; not the channel itself): its wake-up filter sleeps on the
//                        group's word too, and its deferred wakes ring the group once per
//                        flush (hal/ringbus/wake_group.hpp). greenwave run puts the host and
//                        every ECU of a run on one group.
// slcan takes two options, each at most once, in any order (?first&second):
//   baud=<n>             the tty's line speed, one of kSerialBauds (default 115200); a tty only
//   bitrate=<n>          the CAN bit rate, one with a Lawicel S code (slcan::kBitrates:
//                        10000 = S0 … 1000000 = S8; default 500000 = S6)
//                        Numbers are plain decimal digits without a leading zero.
// On failure parse_bus_uri returns false and `error` names the URI and what is wrong.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace gw::hal {

enum class BusScheme { socket_can, ubus, inproc, slcan };

struct BusUri {
  BusScheme scheme = BusScheme::ubus;
  std::string name;  // interface, channel or (slcan) path
  std::string wake_group;  // ?wake=<group>, "" = none (ring buses only)
  std::uint32_t baud = 0;     // slcan ?baud=, 0 = not given (the tty default)
  std::uint32_t bitrate = 0;  // slcan ?bitrate=, 0 = not given (kDefaultSlcanBitrate)
};

// Line speeds a slcan: tty may run at (the termios speeds of Linux, termios(3)).
inline constexpr std::uint32_t kSerialBauds[] = {50,     75,      110,     134,     150,     200,     300,     600,
                                                 1200,   1800,    2400,    4800,    9600,    19200,   38400,   57600,
                                                 115200, 230400,  460800,  500000,  576000,  921600,  1000000, 1152000,
                                                 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};
inline constexpr std::uint32_t kDefaultSlcanBitrate = 500000;

const char* to_string(BusScheme s);
bool parse_bus_uri(std::string_view uri, BusUri& out, std::string& error);
// The canonical text form, "<scheme>:<name>[?wake=<group>]", for slcan
// "slcan:<path>[?baud=<n>][&bitrate=<n>]" (the options given, baud first); parse_bus_uri of it gives u.
std::string format_bus_uri(const BusUri& u);
// The channel-name rule of ubus (see above).
bool valid_ubus_channel(std::string_view channel);

}  // namespace gw::hal
