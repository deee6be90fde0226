#include "sim_host/trace/candump_format.hpp"

#include <cstdio>

#include "hal/can_status.hpp"

namespace gw::sim::trace {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr std::uint8_t kCanFdFdf = 0x04;  // linux/can.h CANFD_FDF

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool fail(std::string& error, std::string message) {
  error = std::move(message);
  return false;
}

}  // namespace

std::string format_candump_frame(const hal::CanFrame& f) {
  char id[16];
  std::snprintf(id, sizeof id, f.extended ? "%08X" : "%03X", f.id);
  std::string s = id;
  s += '#';
  if (f.rtr) {
    s += 'R';
    if (f.len > 0 && f.len <= hal::CanFrame::kMaxClassicLen) s += kHex[f.len];
    return s;
  }
  if (f.fd) {
    s += '#';
    s += kHex[(f.fd_flags | kCanFdFdf) & 0x0F];
  }
  for (std::uint8_t i = 0; i < f.len; ++i) {
    s += kHex[f.data[i] >> 4];
    s += kHex[f.data[i] & 0x0F];
  }
  return s;
}

std::string format_candump_line(std::uint64_t timestamp_us, std::string_view iface, const hal::CanFrame& f) {
  char ts[40];
  std::snprintf(ts, sizeof ts, "(%llu.%06llu) ", static_cast<unsigned long long>(timestamp_us / 1'000'000ULL),
                static_cast<unsigned long long>(timestamp_us % 1'000'000ULL));
  std::string s = ts;
  s += iface;
  s += ' ';
  s += format_candump_frame(f);
  return s;
}

bool parse_candump_frame(std::string_view t, hal::CanFrame& f, std::string& error) {
  f = hal::CanFrame{};
  const auto hash = t.find('#');
  if (hash == std::string_view::npos) return fail(error, "no '#' between CAN ID and data");
  const std::string_view id = t.substr(0, hash);
  if (id.size() != 3 && id.size() != 8) {
    return fail(error, "CAN ID '" + std::string(id) + "' must have 3 (standard) or 8 (extended) hex digits");
  }
  std::uint32_t value = 0;
  for (char c : id) {
    const int v = hex_value(c);
    if (v < 0) return fail(error, "CAN ID '" + std::string(id) + "' is not hex");
    value = (value << 4) | static_cast<std::uint32_t>(v);
  }
  f.extended = id.size() == 8;
  if (f.extended && (value & 0x20000000U) != 0) return fail(error, "error frames (CAN_ERR_FLAG) are not supported");
  f.id = value;
  std::string_view rest = t.substr(hash + 1);
  if (!rest.empty() && (rest[0] == 'R' || rest[0] == 'r')) {
    f.rtr = true;
    if (rest.size() > 2) return fail(error, "remote frame takes at most one DLC digit after 'R'");
    if (rest.size() == 2) {
      const int dlc = hex_value(rest[1]);
      if (dlc < 0 || dlc > 8) return fail(error, "remote frame DLC '" + std::string(1, rest[1]) + "' is not 0..8");
      f.len = static_cast<std::uint8_t>(dlc);
    }
  } else {
    if (!rest.empty() && rest[0] == '#') {
      if (rest.size() < 2) return fail(error, "CAN FD frame lacks its flags nibble after '##'");
      const int flags = hex_value(rest[1]);
      if (flags < 0) return fail(error, "CAN FD flags '" + std::string(1, rest[1]) + "' are not hex");
      f.fd = true;
      f.fd_flags = static_cast<std::uint8_t>(flags & ~kCanFdFdf);
      rest = rest.substr(2);
    }
    std::size_t i = 0;
    while (i < rest.size()) {
      if (rest[i] == '.') {  // can-utils accepts '.' between bytes
        ++i;
        continue;
      }
      if (i + 1 >= rest.size()) return fail(error, "odd number of hex digits in data");
      const int hi = hex_value(rest[i]);
      const int lo = hex_value(rest[i + 1]);
      if (hi < 0 || lo < 0) return fail(error, "data '" + std::string(rest.substr(i, 2)) + "' is not hex");
      const std::uint8_t max = f.fd ? hal::CanFrame::kMaxFdLen : hal::CanFrame::kMaxClassicLen;
      if (f.len >= max) return fail(error, f.fd ? "CAN FD data longer than 64 bytes" : "classic CAN data longer than 8 bytes");
      f.data[f.len++] = static_cast<std::uint8_t>(hi * 16 + lo);
      i += 2;
    }
  }
  const hal::FrameError fe = hal::validate_frame(f);
  if (fe != hal::FrameError::none) return fail(error, hal::to_string(fe));
  return true;
}

bool parse_candump_line(std::string_view line, CandumpRecord& rec, std::string& error) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
  if (line.size() < 3 || line[0] != '(') return fail(error, "line does not start with '(timestamp)'");
  const auto close = line.find(')');
  if (close == std::string_view::npos) return fail(error, "timestamp has no closing ')'");
  const std::string_view ts = line.substr(1, close - 1);
  const auto dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0 || ts.size() - dot - 1 != 6) {
    return fail(error, "timestamp '" + std::string(ts) + "' is not <seconds>.<6-digit microseconds>");
  }
  std::uint64_t sec = 0, usec = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (i == dot) continue;
    if (ts[i] < '0' || ts[i] > '9') return fail(error, "timestamp '" + std::string(ts) + "' has a non-digit");
    if (i < dot) {
      if (sec > 1'000'000'000'000ULL) return fail(error, "timestamp seconds out of range");
      sec = sec * 10 + static_cast<std::uint64_t>(ts[i] - '0');
    } else {
      usec = usec * 10 + static_cast<std::uint64_t>(ts[i] - '0');
    }
  }
  rec.timestamp_us = sec * 1'000'000ULL + usec;
  if (close + 1 >= line.size() || line[close + 1] != ' ') return fail(error, "expected ' ' after the timestamp");
  const std::string_view after = line.substr(close + 2);
  const auto space = after.find(' ');
  if (space == std::string_view::npos || space == 0) return fail(error, "expected '<interface> <frame>' after the timestamp");
  rec.iface = std::string(after.substr(0, space));
  const std::string_view frame = after.substr(space + 1);
  if (frame.find(' ') != std::string_view::npos) return fail(error, "unexpected text after the frame");
  return parse_candump_frame(frame, rec.frame, error);
}

}  // namespace gw::sim::trace
