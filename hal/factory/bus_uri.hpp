// The bus URI grammar, parsed without opening anything:
//   socketcan:<ifname>   a Linux interface name: 1..15 bytes (IFNAMSIZ − 1), no '/', no
//                        whitespace, not "." or ".." (the kernel's dev_valid_name rules)
//   ubus:<channel>       [A-Za-z0-9_.-]{1,64}, not "." or ".." (a file name under the ubus dir)
//   inproc:<channel>     any non-empty name without '?'
// The ring buses (ubus, inproc) take one option:
//   <scheme>:<channel>?wake=<group>   the port joins wake group <group> (the ubus channel-name
//                        rule; not the channel itself): its wake-up filter sleeps on the
//                        group's word too, and its deferred wakes ring the group once per
//                        flush (hal/ringbus/wake_group.hpp). greenwave run puts the host and
//                        every ECU of a run on one group.
// On failure parse_bus_uri returns false and `error` names the URI and what is wrong.
#pragma once

#include <string>
#include <string_view>

namespace gw::hal {

enum class BusScheme { socket_can, ubus, inproc };

struct BusUri {
  BusScheme scheme = BusScheme::ubus;
  std::string name;  // interface or channel
  std::string wake_group;  // ?wake=<group>, "" = none (ring buses only)
};

const char* to_string(BusScheme s);
bool parse_bus_uri(std::string_view uri, BusUri& out, std::string& error);
// The canonical text form, "<scheme>:<name>[?wake=<group>]" (parse_bus_uri(format_bus_uri(u)) gives u).
std::string format_bus_uri(const BusUri& u);
// The channel-name rule of ubus (see above).
bool valid_ubus_channel(std::string_view channel);

}  // namespace gw::hal
