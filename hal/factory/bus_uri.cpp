#include "hal/factory/bus_uri.hpp"

namespace gw::hal {

namespace {

constexpr std::size_t kIfNameMax = 15;  // IFNAMSIZ (16) − the terminating NUL, linux/if.h

bool valid_ifname(std::string_view n) {
  if (n.empty() || n.size() > kIfNameMax || n == "." || n == "..") return false;
  for (char c : n)
    if (c == '/' || c == ':' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f' ||
        c == '\0')
      return false;
  return true;
}

std::string quoted(std::string_view s) {
  std::string q = "'";
  for (char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) {
      static const char* hex = "0123456789abcdef";
      q += "\\x";
      q += hex[static_cast<unsigned char>(c) >> 4];
      q += hex[static_cast<unsigned char>(c) & 0xF];
    } else {
      q += c;
    }
  }
  return q + "'";
}

}  // namespace

const char* to_string(BusScheme s) {
  switch (s) {
    case BusScheme::socket_can: return "socketcan";
    case BusScheme::ubus: return "ubus";
    case BusScheme::inproc: return "inproc";
  }
  return "?";
}

bool valid_ubus_channel(std::string_view c) {
  if (c.empty() || c.size() > 64 || c == "." || c == "..") return false;
  for (char ch : c) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

namespace {

// "?wake=<group>" after a ring-bus channel name: false with `error` when malformed.
bool parse_ring_options(std::string_view uri, std::string_view channel, std::string_view options, BusUri& u,
                        std::string& error) {
  constexpr std::string_view kWake = "wake=";
  if (options.substr(0, kWake.size()) != kWake) {
    error = "bus URI " + quoted(uri) + ": unknown option " + quoted(options.substr(0, options.find('='))) +
            " (the only option is ?wake=<group>)";
    return false;
  }
  const std::string_view group = options.substr(kWake.size());
  if (group.empty()) {
    error = "bus URI " + quoted(uri) + ": missing wake group name after ?wake= (e.g. ?wake=gw-wake)";
    return false;
  }
  if (!valid_ubus_channel(group)) {
    error = "bus URI " + quoted(uri) + ": invalid wake group name " + quoted(group) +
            " (allowed: letters, digits, _ - ., at most 64)";
    return false;
  }
  if (group == channel) {
    error = "bus URI " + quoted(uri) + ": the wake group " + quoted(group) + " cannot be the channel itself";
    return false;
  }
  u.wake_group = std::string(group);
  return true;
}

}  // namespace

bool parse_bus_uri(std::string_view uri, BusUri& out, std::string& error) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos) {
    error = "bus URI " + quoted(uri) + " has no scheme (expected socketcan:<if>, ubus:<channel> or inproc:<channel>)";
    return false;
  }
  const std::string_view scheme = uri.substr(0, colon);
  std::string_view name = uri.substr(colon + 1);
  BusUri u;
  if (scheme == "ubus" || scheme == "inproc") {
    if (const auto q = name.find('?'); q != std::string_view::npos) {
      if (!parse_ring_options(uri, name.substr(0, q), name.substr(q + 1), u, error)) return false;
      name = name.substr(0, q);
    }
  }
  if (scheme == "socketcan") {
    u.scheme = BusScheme::socket_can;
    if (!valid_ifname(name)) {
      error = "bus URI " + quoted(uri) + ": " +
              (name.empty() ? std::string("missing interface name (e.g. socketcan:vcan0)")
                            : "invalid interface name " + quoted(name) + " (1..15 bytes, no '/', ':' or whitespace)");
      return false;
    }
  } else if (scheme == "ubus") {
    u.scheme = BusScheme::ubus;
    if (!valid_ubus_channel(name)) {
      error = "bus URI " + quoted(uri) + ": " +
              (name.empty() ? std::string("missing channel name (e.g. ubus:gw01)")
                            : "invalid channel name " + quoted(name) +
                                  " (allowed: letters, digits, _ - ., at most 64)");
      return false;
    }
  } else if (scheme == "inproc") {
    u.scheme = BusScheme::inproc;
    if (name.empty()) {
      error = "bus URI " + quoted(uri) + ": missing channel name (e.g. inproc:gw01)";
      return false;
    }
  } else {
    error = "bus URI " + quoted(uri) + ": unknown scheme " + quoted(scheme) + " (expected socketcan, ubus or inproc)";
    return false;
  }
  u.name = std::string(name);
  out = std::move(u);
  return true;
}

std::string format_bus_uri(const BusUri& u) {
  return std::string(to_string(u.scheme)) + ":" + u.name + (u.wake_group.empty() ? "" : "?wake=" + u.wake_group);
}

}  // namespace gw::hal
