#include "hal/slcan/slcan_codec.hpp"

#include "hal/can_status.hpp"

namespace gw::hal::slcan {

namespace {

constexpr char kHexUpper[] = "0123456789ABCDEF";

// 0..15 for a hex digit (either case), -1 otherwise.
int hex_value(std::uint8_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool all_hex(const std::uint8_t* s, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (hex_value(s[i]) < 0) return false;
  return true;
}

bool is_digit(std::uint8_t c) { return c >= '0' && c <= '9'; }
bool is_alnum(std::uint8_t c) { return is_digit(c) || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

Line bad(LineError e) {
  Line l;
  l.kind = LineKind::bad;
  l.error = e;
  return l;
}

Line command(Command c, std::uint8_t bitrate_code = 0) {
  Line l;
  l.kind = LineKind::command;
  l.command = c;
  l.bitrate_code = bitrate_code;
  return l;
}

Line reply(Reply r) {
  Line l;
  l.kind = LineKind::reply;
  l.reply = r;
  return l;
}

// t T r R lines. The checks run in order over what is present, so "garbage" means a wrong
// character and "truncated" a valid line's prefix.
Line parse_frame(const std::uint8_t* s, std::size_t n) {
  const bool extended = s[0] == 'T' || s[0] == 'R';
  const bool rtr = s[0] == 'r' || s[0] == 'R';
  const std::size_t id_digits = extended ? 8 : 3;
  const std::size_t head = 1 + id_digits + 1;  // letter, ID, DLC
  const std::size_t id_present = n - 1 < id_digits ? n - 1 : id_digits;
  if (!all_hex(s + 1, id_present)) return bad(LineError::garbage);
  if (n < head) return bad(LineError::truncated);
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < id_digits; ++i) id = (id << 4) | static_cast<std::uint32_t>(hex_value(s[1 + i]));
  if (id > (extended ? 0x1FFFFFFFU : 0x7FFU)) return bad(LineError::id_out_of_range);
  const int dlc = hex_value(s[head - 1]);
  if (dlc < 0) return bad(LineError::garbage);
  if (dlc > CanFrame::kMaxClassicLen) return bad(LineError::dlc_too_large);
  Line l;
  l.kind = LineKind::frame;
  l.frame.id = id;
  l.frame.extended = extended;
  l.frame.rtr = rtr;
  l.frame.len = static_cast<std::uint8_t>(dlc);
  const std::size_t data_chars = n - head;
  if (rtr) {
    if (data_chars == 0) return l;
    return all_hex(s + head, data_chars) ? bad(LineError::overlong) : bad(LineError::garbage);
  }
  if (!all_hex(s + head, data_chars)) return bad(LineError::garbage);
  const std::size_t want = 2U * static_cast<std::size_t>(dlc);
  if (data_chars < want) return bad(LineError::truncated);
  if (data_chars > want) return bad(LineError::overlong);
  for (std::size_t i = 0; i < static_cast<std::size_t>(dlc); ++i)
    l.frame.data[i] =
        static_cast<std::uint8_t>((hex_value(s[head + 2 * i]) << 4) | hex_value(s[head + 2 * i + 1]));
  return l;
}

}  // namespace

const char* to_string(LineError e) {
  switch (e) {
    case LineError::none: return "ok";
    case LineError::garbage: return "garbage";
    case LineError::truncated: return "truncated line";
    case LineError::overlong: return "overlong line";
    case LineError::dlc_too_large: return "DLC > 8";
    case LineError::id_out_of_range: return "ID out of range";
    case LineError::invalid_command: return "invalid command";
  }
  return "?";
}

Line parse_line(const std::uint8_t* s, std::size_t n) {
  if (n == 0) return reply(Reply::ok);
  if (n > kMaxLineChars) return bad(LineError::overlong);
  switch (s[0]) {
    case 't':
    case 'T':
    case 'r':
    case 'R': return parse_frame(s, n);
    case 'O': return n == 1 ? command(Command::open) : bad(LineError::invalid_command);
    case 'C': return n == 1 ? command(Command::close) : bad(LineError::invalid_command);
    case 'S':
      if (n == 2 && s[1] >= '0' && s[1] < '0' + kBitrateCodes)
        return command(Command::bitrate, static_cast<std::uint8_t>(s[1] - '0'));
      return bad(LineError::invalid_command);
    case 'V':
    case 'N': {
      const bool version = s[0] == 'V';
      if (n == 1) return command(version ? Command::version : Command::serial_number);
      if (n != 5) return bad(LineError::invalid_command);
      for (std::size_t i = 1; i < 5; ++i)
        if (version ? !is_digit(s[i]) : !is_alnum(s[i])) return bad(LineError::invalid_command);
      Line l = reply(version ? Reply::version : Reply::serial_number);
      for (std::size_t i = 0; i < 4; ++i) l.info[i] = static_cast<char>(s[1 + i]);
      return l;
    }
    case 'F': {
      if (n == 1) return command(Command::status_flags);
      if (n != 3 || !all_hex(s + 1, 2)) return bad(LineError::invalid_command);
      Line l = reply(Reply::status_flags);
      l.flags = static_cast<std::uint8_t>((hex_value(s[1]) << 4) | hex_value(s[2]));
      return l;
    }
    case 'z': return n == 1 ? reply(Reply::sent_standard) : bad(LineError::garbage);
    case 'Z': return n == 1 ? reply(Reply::sent_extended) : bad(LineError::invalid_command);  // Zn: time stamps
    case 's':  // BTR registers
    case 'L':  // listen only
    case 'P':  // poll one
    case 'A':  // poll all
    case 'X':  // auto poll
    case 'W':  // filter mode
    case 'M':  // acceptance code
    case 'm':  // acceptance mask
    case 'U':  // UART speed
    case 'Q':  // auto start-up
      return bad(LineError::invalid_command);
    default: return bad(LineError::garbage);
  }
}

void LineParser::reset() {
  len_ = 0;
  overlong_ = false;
}

void LineParser::deliver(const Line& line, LineSink& sink) {
  ++counts_.lines;
  switch (line.kind) {
    case LineKind::frame: ++counts_.frames; break;
    case LineKind::command: ++counts_.commands; break;
    case LineKind::reply: ++counts_.replies; break;
    case LineKind::bad:
      switch (line.error) {
        case LineError::garbage: ++counts_.garbage; break;
        case LineError::truncated: ++counts_.truncated; break;
        case LineError::overlong: ++counts_.overlong; break;
        case LineError::dlc_too_large: ++counts_.dlc_too_large; break;
        case LineError::id_out_of_range: ++counts_.id_out_of_range; break;
        case LineError::invalid_command: ++counts_.invalid_commands; break;
        case LineError::none: break;
      }
      break;
  }
  sink.on_line(line);
}

void LineParser::feed(const std::uint8_t* data, std::size_t n, LineSink& sink) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t b = data[i];
    if (b == kCr || b == kBel) {
      if (overlong_) {
        deliver(bad(LineError::overlong), sink);
      } else if (b == kCr) {
        deliver(parse_line(buf_, len_), sink);
      } else if (len_ > 0) {
        deliver(bad(LineError::truncated), sink);  // an unterminated line, then the BEL
      }
      if (b == kBel) deliver(reply(Reply::error), sink);
      reset();
    } else if (overlong_) {
      // discarded up to the terminator
    } else if (b == '\n' && len_ == 0) {
      // a line feed after \r
    } else if (len_ == kMaxLineChars) {
      overlong_ = true;
    } else {
      buf_[len_++] = b;
    }
  }
}

EncodeError check_encodable(const CanFrame& f) {
  if (f.fd) return EncodeError::fd_frame;
  if (validate_frame(f) != FrameError::none) return EncodeError::invalid_frame;
  return EncodeError::none;
}

std::size_t format_frame(const CanFrame& f, std::uint8_t* out) {
  if (check_encodable(f) != EncodeError::none) return 0;
  std::size_t k = 0;
  out[k++] = static_cast<std::uint8_t>(f.rtr ? (f.extended ? 'R' : 'r') : (f.extended ? 'T' : 't'));
  const int id_digits = f.extended ? 8 : 3;
  for (int i = id_digits - 1; i >= 0; --i)
    out[k++] = static_cast<std::uint8_t>(kHexUpper[(f.id >> (4 * i)) & 0xFU]);
  out[k++] = static_cast<std::uint8_t>('0' + f.len);
  if (!f.rtr) {
    for (std::size_t i = 0; i < f.len; ++i) {
      out[k++] = static_cast<std::uint8_t>(kHexUpper[f.data[i] >> 4]);
      out[k++] = static_cast<std::uint8_t>(kHexUpper[f.data[i] & 0xFU]);
    }
  }
  out[k++] = kCr;
  return k;
}

std::size_t format_command(Command c, std::uint8_t bitrate_code, std::uint8_t* out) {
  switch (c) {
    case Command::open: out[0] = 'O'; break;
    case Command::close: out[0] = 'C'; break;
    case Command::version: out[0] = 'V'; break;
    case Command::serial_number: out[0] = 'N'; break;
    case Command::status_flags: out[0] = 'F'; break;
    case Command::bitrate:
      if (bitrate_code >= kBitrateCodes) return 0;
      out[0] = 'S';
      out[1] = static_cast<std::uint8_t>('0' + bitrate_code);
      out[2] = kCr;
      return 3;
  }
  out[1] = kCr;
  return 2;
}

std::size_t format_reply(Reply r, std::uint8_t* out) {
  switch (r) {
    case Reply::ok: out[0] = kCr; return 1;
    case Reply::error: out[0] = kBel; return 1;
    case Reply::sent_standard:
    case Reply::sent_extended:
      out[0] = r == Reply::sent_standard ? 'z' : 'Z';
      out[1] = kCr;
      return 2;
    case Reply::version:
    case Reply::serial_number:
    case Reply::status_flags: return 0;
  }
  return 0;
}

std::size_t format_version_reply(std::uint8_t hardware, std::uint8_t software, std::uint8_t* out) {
  if (hardware > 99 || software > 99) return 0;
  out[0] = 'V';
  out[1] = static_cast<std::uint8_t>('0' + hardware / 10);
  out[2] = static_cast<std::uint8_t>('0' + hardware % 10);
  out[3] = static_cast<std::uint8_t>('0' + software / 10);
  out[4] = static_cast<std::uint8_t>('0' + software % 10);
  out[5] = kCr;
  return 6;
}

std::size_t format_serial_reply(const char* four, std::uint8_t* out) {
  for (std::size_t i = 0; i < 4; ++i)
    if (!is_alnum(static_cast<std::uint8_t>(four[i]))) return 0;
  out[0] = 'N';
  for (std::size_t i = 0; i < 4; ++i) out[1 + i] = static_cast<std::uint8_t>(four[i]);
  out[5] = kCr;
  return 6;
}

std::size_t format_flags_reply(std::uint8_t flags, std::uint8_t* out) {
  out[0] = 'F';
  out[1] = static_cast<std::uint8_t>(kHexUpper[flags >> 4]);
  out[2] = static_cast<std::uint8_t>(kHexUpper[flags & 0xFU]);
  out[3] = kCr;
  return 4;
}

}  // namespace gw::hal::slcan
