#include "sim_host/trace/trace_line.hpp"

#include <array>
#include <cstring>

#include "hal/can_status.hpp"

namespace gw::sim::trace {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr std::uint8_t kCanFdFdf = 0x04;  // linux/can.h CANFD_FDF

// "00".."99", and each byte's two hex digits: the formatter's look-up tables.
constexpr std::array<char, 200> kDigitPairs = [] {
  std::array<char, 200> t{};
  for (int i = 0; i < 100; ++i) {
    t[static_cast<std::size_t>(2 * i)] = static_cast<char>('0' + i / 10);
    t[static_cast<std::size_t>(2 * i + 1)] = static_cast<char>('0' + i % 10);
  }
  return t;
}();
constexpr std::array<char, 512> kHexPairs = [] {
  std::array<char, 512> t{};
  for (int i = 0; i < 256; ++i) {
    t[static_cast<std::size_t>(2 * i)] = kHex[i >> 4];
    t[static_cast<std::size_t>(2 * i + 1)] = kHex[i & 0xF];
  }
  return t;
}();

inline int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

void skip_blanks(std::string_view& s) {
  std::size_t i = 0;
  while (i < s.size() && is_blank(s[i])) ++i;
  s.remove_prefix(i);
}

std::string_view take_word(std::string_view& s) {
  std::size_t i = 0;
  while (i < s.size() && !is_blank(s[i])) ++i;
  const std::string_view w = s.substr(0, i);
  s.remove_prefix(i);
  return w;
}

// "(sec.usec)" with 6 microsecond digits.
bool parse_timestamp(std::string_view& s, std::uint64_t& us, const char*& error) {
  const std::size_t close = s.find(')');
  if (close == std::string_view::npos) return error = "timestamp has no closing ')'", false;
  const std::string_view ts = s.substr(1, close - 1);
  const std::size_t dot = ts.find('.');
  if (dot == std::string_view::npos || dot == 0 || ts.size() - dot - 1 != 6)
    return error = "timestamp is not (<seconds>.<6-digit microseconds>)", false;
  if (dot > 12) return error = "timestamp seconds out of range", false;
  std::uint64_t sec = 0, usec = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (i == dot) continue;
    const char c = ts[i];
    if (c < '0' || c > '9') return error = "timestamp has a non-digit", false;
    if (i < dot) sec = sec * 10 + static_cast<std::uint64_t>(c - '0');
    else usec = usec * 10 + static_cast<std::uint64_t>(c - '0');
  }
  us = sec * 1'000'000ULL + usec;
  s.remove_prefix(close + 1);
  return true;
}

bool parse_id(std::string_view id, hal::CanFrame& f, bool& error_frame, const char*& error) {
  if (id.size() != 3 && id.size() != 8) return error = "CAN ID must have 3 (standard) or 8 (extended) hex digits", false;
  std::uint32_t v = 0;
  for (char c : id) {
    const int h = hex_value(c);
    if (h < 0) return error = "CAN ID is not hex", false;
    v = (v << 4) | static_cast<std::uint32_t>(h);
  }
  f.extended = id.size() == 8;
  error_frame = f.extended && (v & kCanErrFlag) != 0;
  f.id = error_frame ? (v & ~kCanErrFlag) : v;
  return true;
}

LineKind finish(hal::CanFrame& f, bool error_frame, const char*& error) {
  if (error_frame) {
    if (f.rtr || f.fd || f.len > 8) return error = "error frame must be a classic 8-byte frame", LineKind::bad;
    f.extended = false;
    return LineKind::error;
  }
  const hal::FrameError fe = hal::validate_frame(f);
  if (fe != hal::FrameError::none) return error = hal::to_string(fe), LineKind::bad;
  return LineKind::frame;
}

// "123#DEADBEEF", "123#R3", "123##1DEAD".
LineKind parse_compact(std::string_view t, hal::CanFrame& f, const char*& error) {
  const std::size_t hash = t.find('#');
  if (hash == std::string_view::npos) return error = "no '#' between CAN ID and data", LineKind::bad;
  bool error_frame = false;
  if (!parse_id(t.substr(0, hash), f, error_frame, error)) return LineKind::bad;
  std::string_view rest = t.substr(hash + 1);
  if (!rest.empty() && (rest[0] == 'R' || rest[0] == 'r')) {
    f.rtr = true;
    if (rest.size() > 2) return error = "remote frame takes at most one DLC digit after 'R'", LineKind::bad;
    if (rest.size() == 2) {
      const int dlc = hex_value(rest[1]);
      if (dlc < 0 || dlc > 8) return error = "remote frame DLC is not 0..8", LineKind::bad;
      f.len = static_cast<std::uint8_t>(dlc);
    }
    return finish(f, error_frame, error);
  }
  if (!rest.empty() && rest[0] == '#') {
    if (rest.size() < 2) return error = "CAN FD frame lacks its flags nibble after '##'", LineKind::bad;
    const int flags = hex_value(rest[1]);
    if (flags < 0) return error = "CAN FD flags are not hex", LineKind::bad;
    f.fd = true;
    f.fd_flags = static_cast<std::uint8_t>(flags & ~kCanFdFdf);
    rest.remove_prefix(2);
  }
  const std::uint8_t max = f.fd ? hal::CanFrame::kMaxFdLen : hal::CanFrame::kMaxClassicLen;
  std::size_t i = 0;
  const std::size_t n = rest.size();
  while (i < n) {
    if (rest[i] == '.') {  // can-utils accepts '.' between bytes
      ++i;
      continue;
    }
    if (i + 1 >= n) return error = "odd number of hex digits in data", LineKind::bad;
    const int hi = hex_value(rest[i]);
    const int lo = hex_value(rest[i + 1]);
    if (hi < 0 || lo < 0) return error = "data is not hex", LineKind::bad;
    if (f.len >= max) return error = f.fd ? "CAN FD data longer than 64 bytes" : "classic CAN data longer than 8 bytes", LineKind::bad;
    f.data[f.len++] = static_cast<std::uint8_t>(hi * 16 + lo);
    i += 2;
  }
  return finish(f, error_frame, error);
}

// "123   [4]  DE AD BE EF" (after the interface), "[0]  remote request", FD "[12]".
LineKind parse_spaced(std::string_view id, std::string_view rest, hal::CanFrame& f, const char*& error) {
  bool error_frame = false;
  if (!parse_id(id, f, error_frame, error)) return LineKind::bad;
  skip_blanks(rest);
  const std::string_view dlc_word = take_word(rest);
  if (dlc_word.size() < 3 || dlc_word.front() != '[' || dlc_word.back() != ']')
    return error = "expected '[len]' after the CAN ID", LineKind::bad;
  unsigned len = 0;
  for (char c : dlc_word.substr(1, dlc_word.size() - 2)) {
    if (c < '0' || c > '9' || len > 64) return error = "'[len]' is not a number", LineKind::bad;
    len = len * 10 + static_cast<unsigned>(c - '0');
  }
  if (len > 64) return error = "'[len]' is above 64", LineKind::bad;
  skip_blanks(rest);
  if (rest.substr(0, 14) == "remote request") {
    f.rtr = true;
    f.len = static_cast<std::uint8_t>(len);
    return finish(f, error_frame, error);
  }
  f.fd = len > 8;
  std::uint8_t got = 0;
  while (got < len) {
    skip_blanks(rest);
    const std::string_view b = take_word(rest);
    if (b.size() != 2) return error = b.empty() ? "fewer data bytes than '[len]'" : "data byte is not two hex digits", LineKind::bad;
    const int hi = hex_value(b[0]);
    const int lo = hex_value(b[1]);
    if (hi < 0 || lo < 0) return error = "data is not hex", LineKind::bad;
    f.data[got++] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.len = got;
  skip_blanks(rest);
  // candump -a appends the ASCII view in quotes, -e appends ERRORFRAME and its decoding.
  if (!rest.empty() && rest.front() != '\'' && rest.substr(0, 10) != "ERRORFRAME")
    return error = "more data bytes than '[len]'", LineKind::bad;
  return finish(f, error_frame, error);
}

}  // namespace

LineKind parse_trace_line(std::string_view s, TraceLine& out, const char*& error) {
  while (!s.empty() && (s.back() == '\r' || is_blank(s.back()))) s.remove_suffix(1);
  skip_blanks(s);
  if (s.empty() || s.front() == '#') return LineKind::skip;
  out.frame = hal::CanFrame{};
  out.has_timestamp = false;
  if (s.front() == '(') {
    if (!parse_timestamp(s, out.timestamp_us, error)) return LineKind::bad;
    out.has_timestamp = true;
    if (s.empty() || !is_blank(s.front())) return error = "expected ' ' after the timestamp", LineKind::bad;
    skip_blanks(s);
  }
  out.iface = take_word(s);
  if (out.iface.empty()) return error = "no interface name", LineKind::bad;
  if (s.empty()) return error = "no frame after the interface name", LineKind::bad;
  skip_blanks(s);
  const std::string_view first = take_word(s);
  if (first.find('#') != std::string_view::npos) {
    skip_blanks(s);
    // candump -l may be followed by a direction flag (T/R) in newer can-utils.
    if (!s.empty() && !(s.size() == 1 && (s[0] == 'T' || s[0] == 'R'))) return error = "unexpected text after the frame", LineKind::bad;
    return parse_compact(first, out.frame, error);
  }
  return parse_spaced(first, s, out.frame, error);
}

std::size_t format_candump_line_to(char* buf, std::uint64_t timestamp_us, std::string_view iface,
                                   const hal::CanFrame& f) {
  char* p = buf;
  *p++ = '(';
  // Seconds, then 6 microsecond digits: two digits per table look-up, no printf.
  std::uint64_t sec = timestamp_us / 1'000'000ULL;
  auto usec = static_cast<std::uint32_t>(timestamp_us % 1'000'000ULL);
  char tmp[24];
  char* const end = tmp + sizeof(tmp);
  char* q = end;
  while (sec >= 100) {
    q -= 2;
    std::memcpy(q, &kDigitPairs[2 * (sec % 100)], 2);
    sec /= 100;
  }
  if (sec >= 10) {
    q -= 2;
    std::memcpy(q, &kDigitPairs[2 * sec], 2);
  } else {
    *--q = static_cast<char>('0' + sec);
  }
  std::memcpy(p, q, static_cast<std::size_t>(end - q));
  p += end - q;
  *p++ = '.';
  for (int i = 4; i >= 0; i -= 2) {
    std::memcpy(p + i, &kDigitPairs[2 * (usec % 100)], 2);
    usec /= 100;
  }
  p += 6;
  *p++ = ')';
  *p++ = ' ';
  const std::size_t il = iface.size() < 64 ? iface.size() : 64;
  std::memcpy(p, iface.data(), il);
  p += il;
  *p++ = ' ';
  const int digits = f.extended ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) *p++ = kHex[(f.id >> (4 * i)) & 0xF];
  *p++ = '#';
  if (f.rtr) {
    *p++ = 'R';
    if (f.len > 0 && f.len <= hal::CanFrame::kMaxClassicLen) *p++ = kHex[f.len];
  } else {
    if (f.fd) {
      *p++ = '#';
      *p++ = kHex[(f.fd_flags | kCanFdFdf) & 0x0F];
    }
    const std::uint8_t len = f.len <= hal::CanFrame::kMaxFdLen ? f.len : hal::CanFrame::kMaxFdLen;
    for (std::uint8_t i = 0; i < len; ++i) {
      std::memcpy(p, &kHexPairs[2 * f.data[i]], 2);
      p += 2;
    }
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - buf);
}

}  // namespace gw::sim::trace
