#include "hal/factory/bus_uri.hpp"

#include "hal/slcan/slcan_codec.hpp"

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
    case BusScheme::slcan: return "slcan";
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

bool valid_slcan_path(std::string_view p) {
  if (p.empty() || p.size() > 4096) return false;
  for (char c : p)
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7F) return false;
  return true;
}

// A decimal number without sign or leading zero that fits 32 bits; false otherwise.
bool parse_decimal(std::string_view v, std::uint32_t& out) {
  if (v.empty() || v.size() > 10 || (v[0] == '0' && v.size() > 1)) return false;
  std::uint64_t x = 0;
  for (char c : v) {
    if (c < '0' || c > '9') return false;
    x = x * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (x > 0xFFFFFFFFULL) return false;
  out = static_cast<std::uint32_t>(x);
  return true;
}

std::string baud_list() {
  std::string s;
  for (std::uint32_t b : kSerialBauds) s += (s.empty() ? "" : ", ") + std::to_string(b);
  return s;
}

std::string bitrate_list() {
  std::string s;
  for (std::uint8_t n = 0; n < slcan::kBitrateCodes; ++n)
    s += (s.empty() ? "" : ", ") + std::to_string(slcan::kBitrates[n]) + " (S" + std::to_string(n) + ")";
  return s;
}

// "baud=<n>&bitrate=<n>" (either order, each once) after a slcan path.
bool parse_slcan_options(std::string_view uri, std::string_view options, BusUri& u, std::string& error) {
  const std::string where = "bus URI " + quoted(uri) + ": ";
  bool have_baud = false, have_bitrate = false;
  while (true) {
    const auto amp = options.find('&');
    const std::string_view opt = options.substr(0, amp);
    const auto eq = opt.find('=');
    const std::string_view key = opt.substr(0, eq);
    const std::string_view value = eq == std::string_view::npos ? std::string_view() : opt.substr(eq + 1);
    if (key.empty()) {
      error = where + "empty option (slcan takes ?baud=<line speed> and &bitrate=<CAN bit rate>)";
      return false;
    }
    if (key != "baud" && key != "bitrate") {
      error = where + "unknown option " + quoted(key) + " (slcan takes ?baud=<line speed> and &bitrate=<CAN bit rate>)";
      return false;
    }
    bool& seen = key == "baud" ? have_baud : have_bitrate;
    if (seen) {
      error = where + "option " + quoted(key) + " given twice";
      return false;
    }
    seen = true;
    std::uint32_t n = 0;
    if (key == "baud") {
      bool known = false;
      if (parse_decimal(value, n))
        for (std::uint32_t b : kSerialBauds) known = known || b == n;
      if (!known) {
        error = where + "baud " + quoted(value) + " is not a serial line speed (one of " + baud_list() + ")";
        return false;
      }
      u.baud = n;
    } else {
      if (!parse_decimal(value, n) || slcan::bitrate_code(n) < 0) {
        error = where + "bitrate " + quoted(value) + " has no SLCAN S code (one of " + bitrate_list() + ")";
        return false;
      }
      u.bitrate = n;
    }
    if (amp == std::string_view::npos) return true;
    options = options.substr(amp + 1);
  }
}

}  // namespace

bool parse_bus_uri(std::string_view uri, BusUri& out, std::string& error) {
  const auto colon = uri.find(':');
  if (colon == std::string_view::npos) {
    error = "bus URI " + quoted(uri) +
            " has no scheme (expected socketcan:<if>, ubus:<channel>, inproc:<channel> or slcan:<path>)";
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
  } else if (scheme == "slcan") {
    if (const auto q = name.find('?'); q != std::string_view::npos) {
      if (!parse_slcan_options(uri, name.substr(q + 1), u, error)) return false;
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
  } else if (scheme == "slcan") {
    u.scheme = BusScheme::slcan;
    if (!valid_slcan_path(name)) {
      error = "bus URI " + quoted(uri) + ": " +
              (name.empty() ? std::string("missing device path (e.g. slcan:/dev/ttyACM0)")
                            : "invalid device path " + quoted(name) +
                                  " (at most 4096 bytes, no whitespace or control characters)");
      return false;
    }
  } else {
    error = "bus URI " + quoted(uri) + ": unknown scheme " + quoted(scheme) +
            " (expected socketcan, ubus, inproc or slcan)";
    return false;
  }
  u.name = std::string(name);
  out = std::move(u);
  return true;
}

std::string format_bus_uri(const BusUri& u) {
  std::string s = std::string(to_string(u.scheme)) + ":" + u.name;
  if (!u.wake_group.empty()) s += "?wake=" + u.wake_group;
  if (u.baud != 0) s += "?baud=" + std::to_string(u.baud);
  if (u.bitrate != 0) s += (u.baud != 0 ? "&bitrate=" : "?bitrate=") + std::to_string(u.bitrate);
  return s;
}

}  // namespace gw::hal
